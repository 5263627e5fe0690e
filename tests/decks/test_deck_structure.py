"""The shape of the deck layer (decks/README.md, "How a lab deck reads"): no shell script, every
include one level below a deck and by a literal path, no include file written by a deck, each
lab deck at most 40 lines. Read from the files, no simulation."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"
COMMON = DECKS / "common"
LAB = ("triaxial_drained", "triaxial_undrained", "cyclic", "oedometer")
ALL = LAB + ("prepare",)
# an include: a command of its own or one of the commands of an `if` ("include X" quoted)
INCLUDE = re.compile(r"""(?:^|["'])\s*include\s+([^\s"']+)""")
LITERAL = re.compile(r"^\$\{deckdir\}/common/([A-Za-z0-9_]+\.in)$")


def lines(path: Path) -> list[str]:
    """the commands of an input file: continuation lines joined, comment lines and blanks
    dropped"""
    text = path.read_text(encoding="utf-8").replace("&\n", " ")
    return [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]


def includes(path: Path) -> list[str]:
    return [m for ln in lines(path) for m in INCLUDE.findall(ln)]


def test_the_patterns_see_what_they_look_for(tmp_path):
    """a string-built include, a nested one and one inside an `if` are found"""
    deck = tmp_path / "x.in"
    deck.write_text('include ${deckdir}/common/cell_${cell}.in\n'
                    'if "${a} == 1" then "include ${deckdir}/common/material.in" &\n'
                    '  else "include ${rundir}/resume.in"\n# include not/this.in\n')
    assert includes(deck) == ["${deckdir}/common/cell_${cell}.in", "${deckdir}/common/material.in",
                              "${rundir}/resume.in"]
    assert not LITERAL.match("${deckdir}/common/cell_${cell}.in")
    assert LITERAL.match("${deckdir}/common/material.in")


def test_no_shell_script():
    assert not list(DECKS.rglob("*.sh"))
    for f in sorted(DECKS.rglob("*.in")):
        assert not [ln for ln in lines(f) if re.search(r"\bshell\s+(sh|bash|awk)\b", ln)], f


@pytest.mark.parametrize("deck", ALL)
def test_includes_are_one_level_deep_by_literal_paths(deck):
    for target in includes(DECKS / f"{deck}.in"):
        m = LITERAL.match(target)
        assert m, f"{deck}.in: include {target}: not a file of decks/common by a literal path"
        included = COMMON / m.group(1)
        assert included.is_file(), f"{deck}.in: include {target}: no such file"
        assert not includes(included), f"common/{m.group(1)} includes {includes(included)}"


def test_every_common_file_is_used_and_includes_nothing():
    used = {LITERAL.match(t).group(1) for d in ALL for t in includes(DECKS / f"{d}.in")
            if LITERAL.match(t)}
    # (read by tropdem_deck options, not included)
    used |= {"defaults.in", "preset_paper.in", "preset_quick.in"}
    files = {f.name for f in COMMON.glob("*.in")}
    assert files == used, f"unused: {sorted(files - used)}, missing: {sorted(used - files)}"
    for name in files:
        assert not includes(COMMON / name), name


def test_no_deck_writes_an_include_file():
    """what the decks write with print ... file|append: never an input file (.in)"""
    for f in sorted(DECKS.rglob("*.in")):
        for ln in lines(f):
            for target in re.findall(r"\b(?:file|append)\s+(\S+)", ln):
                assert not target.rstrip("'\"").endswith(".in"), f"{f.name}: writes {target}"
    # nor any file a deck writes (the sample's .vars is a record: the lab decks take d50 and
    # r_min from the spheres, tropdem_deck grains)
    written = {t.rstrip("'\"") for f in DECKS.rglob("*.in") for ln in lines(f)
               for t in re.findall(r"\b(?:file|append)\s+(\S+)", ln)}
    included = {t for f in DECKS.rglob("*.in") for t in includes(f)}
    assert "${sample_base}.vars" not in included
    assert not written & included, written & included


@pytest.mark.parametrize("deck", LAB)
def test_lab_deck_fits_one_screen(deck):
    n = len((DECKS / f"{deck}.in").read_text(encoding="utf-8").splitlines())
    assert n <= 40, f"{deck}.in: {n} lines"


@pytest.mark.parametrize("deck", ALL)
def test_jumps_stay_in_the_deck(deck):
    for ln in lines(DECKS / f"{deck}.in"):
        for target in re.findall(r"""(?:^|["'])\s*jump\s+(\S+)""", ln):
            assert target == "SELF", f"{deck}.in: jump {target}"
