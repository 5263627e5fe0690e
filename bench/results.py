"""bench/RESULTS.md: the one report of the benchmarks. Each section is written by the script
that measured its numbers, between markers, and a script rewrites only its own section: the
others stay as their last run wrote them (a quick run does not erase hours of paper-size
numbers). No section is edited by hand; notes and hand measurements are in docs/performance.md.

    write_section("decks", text)     replace (or add) the section, keep the others
    section("decks")                 the section's text as last written, or None
"""
from __future__ import annotations

import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "RESULTS.md"

# the sections in the order of the file, and the command that writes each
SECTIONS = {
    "bench": "bench/run_bench.py",
    "decks": "bench/run_bench.py --decks (bench/deck_times.py)",
    "timestep": "bench/timestep_study.py",
    "comm": "bench/comm_study.py",
    "prep": "bench/prep_search.py",
    "prepcost": "bench/prep_costs.py",
}

HEAD = """# tropdem benchmarks

Written by the benchmark scripts, each section by the script named in its marker, from the
numbers of its own runs (date, commit, machine and load given in the section). Rerunning one
script rewrites its section only. What the numbers mean and what was measured by hand:
[docs/performance.md](../docs/performance.md).
"""

_BLOCK = re.compile(r"<!-- section (\w+): written by [^\n]*? -->\n(.*?)<!-- end \1 -->\n", re.S)


def sections(path: Path = RESULTS) -> dict[str, str]:
    """Every section of the report at path (name -> text), in the file's order."""
    if not Path(path).exists():
        return {}
    return {m.group(1): m.group(2) for m in _BLOCK.finditer(Path(path).read_text())}


def section(name: str, path: Path = RESULTS) -> str | None:
    return sections(path).get(name)


def render(blocks: dict[str, str]) -> str:
    """The report: the head, then the known sections in SECTIONS' order, then any other."""
    order = [n for n in SECTIONS if n in blocks] + [n for n in blocks if n not in SECTIONS]
    out = [HEAD]
    for name in order:
        writer = SECTIONS.get(name, "an unknown script")
        out.append(f"<!-- section {name}: written by {writer}; do not edit -->\n"
                   f"{blocks[name].rstrip()}\n<!-- end {name} -->\n")
    return "\n".join(out)


def write_section(name: str, text: str, path: Path = RESULTS) -> None:
    """Replace the section name of the report at path by text (add it if missing)."""
    if name not in SECTIONS:
        raise ValueError(f"unknown section {name!r} (known: {', '.join(SECTIONS)})")
    blocks = sections(path)
    blocks[name] = text
    Path(path).write_text(render(blocks))
