"""Only the figures the report shows are committed (issue 27 item 5): the PNGs git keeps under
validation/ are exactly those REPORT.md links (validation/REPORT.md, validation/paper/REPORT.md:
the figures folder, validation/report.py SHOWN), every link resolves to a kept file, and each
figures.txt lists only kept figures. The per-run figures (tropdem-post's report of a group,
validation/fig<G>/) are remade by `make paper` and ignored."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation"))
import report  # noqa: E402

LINK = re.compile(r"!\[[^\]]*\]\(([^)\s]+\.png)\)")


def tracked() -> set[Path]:
    proc = subprocess.run(["git", "-C", str(ROOT), "ls-files", "validation"], stdout=subprocess.PIPE,
                          stderr=subprocess.DEVNULL, text=True)
    if proc.returncode != 0:
        pytest.skip("not a git checkout")
    return {Path(p) for p in proc.stdout.split()}


def links(report_md: Path) -> set[Path]:
    """The PNGs a report links, as paths from the repository root."""
    if not report_md.is_file():
        return set()
    return {(report_md.parent / m).resolve().relative_to(ROOT)
            for m in LINK.findall(report_md.read_text())}


def test_link_pattern_reads_a_report_line():
    line = "- ![q-ea: A, B; mean and min–max band over 3 seeds](figures/fig7/q_ea.png) q-ea: A"
    assert LINK.findall(line) == ["figures/fig7/q_ea.png"]
    assert LINK.findall("- not drawn: ev-ea: why") == []


def test_only_the_shown_figures_are_committed():
    kept = tracked()
    pngs = {p for p in kept if p.suffix == ".png"}
    shown = set()
    for rep in (ROOT / "validation" / "REPORT.md", ROOT / "validation" / "paper" / "REPORT.md"):
        shown |= links(rep)
    assert shown, "validation/REPORT.md links no figure"
    assert shown - kept == set(), "linked but not committed"
    assert pngs - shown == set(), "committed but not shown by a report"
    assert all(p.parts[1] == report.SHOWN or p.parts[1:3] == ("paper", report.SHOWN) for p in pngs)


def test_figure_lists_name_committed_figures():
    kept = tracked()
    for lst in (ROOT / "validation").glob(f"**/{report.SHOWN}/fig*/figures.txt"):
        for ln in lst.read_text().splitlines():
            path = ln.split("\t", 1)[0]
            if path != "MISSING":
                assert Path(path) in kept, (lst, path)
