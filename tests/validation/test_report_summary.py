"""REPORT.md's summary and its section "what differs from the paper and why"
(validation/report.py assemble): one summary row per claim of the claims table with the
paper's words, our mean ± spread, the verdict, the commit of its section's runs and the commits
that changed the decks or the plugin since (counted by git in a repository built here); the
claims not reproduced with their numbers and what was investigated (validation/differences.yaml);
a group's section with the paper's words before its figures."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation"))
import claims as C  # noqa: E402
import report  # noqa: E402
from tests.validation.test_validation_claims import CONFIG, LEVEL, build  # noqa: E402

CLAIMS = C.read_claims()


def git_repo(tmp_path: Path):
    repo = tmp_path / "repo"
    repo.mkdir()
    subprocess.run(["git", "init", "-q", str(repo)], check=True)

    def commit(path: str, text: str) -> str:
        f = repo / path
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
        g = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
        subprocess.run(g + ["add", "-A"], check=True)
        subprocess.run(g + ["commit", "-q", "-m", f"change {path}"], check=True)
        return subprocess.run(g + ["rev-parse", "--short=10", "HEAD"], check=True, text=True,
                              stdout=subprocess.PIPE).stdout.strip()
    return repo, commit


def cfg_out(out: Path) -> dict:
    return dict(CONFIG, levels=dict(CONFIG["levels"], fast=dict(CONFIG["levels"]["fast"], out=str(out))))


def stamp(runs_dir: Path, commit: str) -> None:
    """Every summary.json records the commit its run was made at (tropdem_json)."""
    for s in runs_dir.glob("*/summary.json"):
        s.write_text(json.dumps(dict(json.loads(s.read_text()), tropdem_commit=commit)))


def summary_rows(full: str) -> dict[str, list[str]]:
    head = "| " + " | ".join(report.SUMMARY_HEADER) + " |"
    lines = full.splitlines()
    rows = {}
    for ln in lines[lines.index(head) + 2:]:
        if not ln.startswith("| "):
            break
        cells = [c.strip() for c in ln.strip()[2:-2].split(" | ")]
        rows[cells[0].strip("`")] = cells
    return rows


def test_summary_has_each_claims_run_commit_and_staleness(tmp_path, monkeypatch):
    """Group 16's runs made at commit c1, then two watched commits (a deck, the plugin) and
    one that is not (a manual page): its claim's row says c1 and '2 (newest c3)'; group 17's
    runs at c3: '0'; every other claim 'not run' with '–'; the numbers are the section's."""
    monkeypatch.chdir(tmp_path)
    repo, commit = git_repo(tmp_path)
    c1 = commit("decks/a.in", "1")
    commit("decks/a.in", "2")
    commit("decks/README.md", "manual")
    c3 = commit("pair_styles/src/p.cpp", "3")
    monkeypatch.setattr(report, "ROOT", repo)
    runs_dir = tmp_path / "runs" / "paper"
    build(tmp_path, "16.contract_14", [True] * 3)
    stamp(runs_dir, c1)
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    (out / "sections" / "fig16.md").write_text(report.section(CONFIG, LEVEL, "16", tmp_path))
    for d in runs_dir.glob("*"):                       # group 17's runs, made later
        if d.is_dir() and d.name != "samples":
            shutil.rmtree(d)
    build(tmp_path, "17.one_csl", [True] * 3)
    stamp(runs_dir, c3)
    (out / "sections" / "fig17.md").write_text(report.section(CONFIG, LEVEL, "17", tmp_path))
    full = report.assemble(cfg_out(out), LEVEL, out / "REPORT.md")
    rows = summary_rows(full)
    assert list(rows) == [c["id"] for c in CLAIMS]             # every claim, the table's order
    r = rows["16.contract_14"]
    assert r[3] == "**reproduced**" and r[4] == c1 and r[5] == f"2 (newest {c3[:7]})"
    assert r[1] == "Fig. 16: " + next(c["paper"] for c in CLAIMS if c["id"] == "16.contract_14")
    # the synthetic 400 kPa run contracts until 15 %, the others to their end at 20 %
    assert "smallest εa at the largest contraction (%) 15 ± 0;" in r[2] and "(3 seeds)" in r[2]
    for cid in ("17.one_M", "17.e_decides", "17.one_csl"):
        assert rows[cid][4:] == [c3, "0"], rows[cid]
    for cid, row in rows.items():
        if cid.split(".")[0] not in ("16", "17"):
            assert row[2:] == ["–", "**not run**", "–", "–"], row
    # the summary comes first, before the section of what differs and the groups' table
    assert full.index("## Summary") < full.index("| claim | paper |") < full.index("| figure group |")


def test_differences_list_the_open_claims_with_what_was_investigated(tmp_path, monkeypatch):
    """A claim within scatter and one not reproduced are listed with their numbers and the
    notes of validation/differences.yaml (a written note, or 'nothing recorded yet'); the notes
    of a reproduced claim are not shown; the config's group notes follow; an id that is not a
    claim is an ERROR naming it."""
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "7.fine_share", [True, False, True])              # within scatter
    build(tmp_path, "16.contract_14", [False] * 3)                    # not reproduced
    build(tmp_path, "5.fine_falls", [True] * 3)                       # reproduced
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    for g in ("5", "7", "16"):
        (out / "sections" / f"fig{g}.md").write_text(report.section(CONFIG, LEVEL, g, tmp_path))
    diff = tmp_path / "differences.yaml"
    diff.write_text(yaml.safe_dump({"claims": {"16.contract_14": ["tried A: onset 8 %"],
                                               "5.fine_falls": ["not to be shown"]}}))
    monkeypatch.setattr(report, "DIFFERENCES", diff)
    full = report.assemble(cfg_out(out), LEVEL, out / "REPORT.md")
    block = full[full.index("## Not reproduced, and what differs from the paper and why"):
                 full.index("| figure group |")]
    rows = summary_rows(full)
    assert rows["7.fine_share"][3] == "**within scatter**"
    assert rows["16.contract_14"][3] == "**not reproduced**"
    assert rows["5.fine_falls"][3] == "**reproduced**"
    assert f"- `7.fine_share` (within scatter): {rows['7.fine_share'][1]} — ours: " \
           f"{rows['7.fine_share'][2]}\n  - investigated: nothing recorded yet" in block
    assert f"- `16.contract_14` (not reproduced): {rows['16.contract_14'][1]} — ours: " \
           f"{rows['16.contract_14'][2]}\n  - investigated: tried A: onset 8 %" in block
    assert "5.fine_falls" not in block and "not to be shown" not in full
    # a claim not run is not listed as a difference
    assert "7.coarse_stiffest" not in block
    for n in CONFIG["groups"]["7"]["notes"]:
        assert f"- Figs. 7-9: {n}" in block
    diff.write_text(yaml.safe_dump({"claims": {"7.no_such_claim": ["x"]}}))
    with pytest.raises(ValueError, match="ERROR: differences.yaml: claims: 7.no_such_claim"):
        report.assemble(cfg_out(out), LEVEL, out / "REPORT.md")


def test_committed_differences_name_claims_of_the_table():
    notes = report.read_differences(CLAIMS)
    assert notes and all(isinstance(n, list) and n for n in notes.values())


def test_section_has_the_papers_words_before_its_figures(tmp_path, monkeypatch):
    """Each claim of the group with the paper's words (and its verdict) before the figures,
    which are those of the report's figures folder; the seeds and the band are said."""
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "16.contract_14", [True] * 3)
    out = tmp_path / CONFIG["levels"][LEVEL]["out"]              # the level's report folder
    shown = report.shown_dir(out, "16")
    shown.mkdir(parents=True)
    (shown / "figures.txt").write_text(f"{shown / 'q_ea.png'}\tq-ea: 100 kPa\nMISSING\tev-ea: why\n")
    text = report.section(CONFIG, LEVEL, "16", out)
    words = next(c["paper"] for c in CLAIMS if c["id"] == "16.contract_14")
    line = f"- Fig. 16 (`16.contract_14`, reproduced): {words}"
    assert line in text
    assert text.index("**The paper**") < text.index(line) < text.index("**Figures** (runs on 3 seeds")
    assert "- ![q-ea: 100 kPa](figures/fig16/q_ea.png) q-ea: 100 kPa" in text
    assert "- not drawn: ev-ea: why" in text
    assert text.index("**Figures**") < text.index("**Claims**")
    # one seed (the quick level): said so
    assert "**Figures** (one seed)" in report.section(CONFIG, "quick", "16", out)


def test_summary_has_every_claim_even_if_its_section_lacks_it(tmp_path, monkeypatch):
    """A section written before one of its group's claims was in the table (here: group 17's
    section with the row of 17.e_decides taken out) still gives every claim a summary row: the
    section's own rows for the others, 'not run' with 'not in its section' for that one, the
    section's run commit on both."""
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "17.one_csl", [True] * 3)
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    body = report.section(CONFIG, LEVEL, "17", tmp_path)
    assert "| `17.e_decides` |" in body
    old = "\n".join(ln for ln in body.splitlines() if not ln.startswith("| `17.e_decides` |"))
    (out / "sections" / "fig17.md").write_text(old)
    rows = summary_rows(report.assemble(cfg_out(out), LEVEL, out / "REPORT.md"))
    assert list(rows) == [c["id"] for c in CLAIMS]
    assert rows["17.one_csl"][3] == "**reproduced**"
    lacking = rows["17.e_decides"]
    assert lacking[2:4] == [f"– (not in its section: `make paper LEVEL={LEVEL} FIG=17`)", "**not run**"]
    assert lacking[4] == rows["17.one_csl"][4] != "–"
    assert lacking[1] == "Figs. 17–18: " + next(c["paper"] for c in CLAIMS if c["id"] == "17.e_decides")


def test_wall_time_without_runs_is_not_measured(tmp_path, monkeypatch):
    """Assembled where no run is (no runs/ folder): the campaign's wall time is 'not measured',
    not 0 h; every claim 'not run'."""
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    full = report.assemble(cfg_out(out), LEVEL, out / "REPORT.md")
    preset = CONFIG["levels"][LEVEL]["preset"]
    assert f"LAMMPS wall time: not measured (no job's log.lammps under runs/{preset}/" in full
    assert "0.00 h" not in full
    assert all(r[3] == "**not run**" for r in summary_rows(full).values())


def test_claims_changed_is_the_newest_change_of_the_table_or_its_code():
    """The summary's 'last changed' commit: the newest commit that changed validation/claims.py
    or a row of docs/model.md §9 — not one that edited another part of docs/model.md (there
    were such commits after it when this test was written: adbbc8d, ecb21fd)."""
    got = report.claims_changed()
    assert got, "no commit found"
    c = got.split()[0]

    def changes(rev):
        return ("validation/claims.py" in report.git("show", "--format=", "--name-only", rev).split()
                or report.claims_at(rev) != report.claims_at(f"{rev}^"))

    assert changes(c)
    newer = report.git("log", "--format=%h", f"{c}..HEAD", "--", "docs/model.md", "validation/claims.py").split()
    assert not [n for n in newer if changes(n)]
