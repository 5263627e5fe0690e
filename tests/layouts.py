"""The project's one-source layouts, read from their source for the tests (test_layouts.py
checks every other copy against them)."""
from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
CONTACT_HEADER = ROOT / "pair_styles" / "src" / "contact_columns.h"


class Column(NamedTuple):
    name: str
    unit: str
    meaning: str


def contact_columns() -> list[Column]:
    """The per-contact values of the pair (single(), compute contact/local columns 3..), in
    order, from the CONTACT_COLUMNS table of pair_styles/src/contact_columns.h."""
    text = CONTACT_HEADER.read_text(encoding="utf-8")
    m = re.search(r"CONTACT_COLUMNS\[\]\s*=\s*\{(.*?)\n\};", text, re.S)
    assert m, f"{CONTACT_HEADER}: no CONTACT_COLUMNS table"
    rows = re.findall(r'\{\s*"([^"]*)",\s*"([^"]*)",\s*"([^"]*)"\s*\}', m.group(1))
    assert rows, f"{CONTACT_HEADER}: CONTACT_COLUMNS has no entries"
    return [Column(*r) for r in rows]


# the contact dump's columns: the pair atoms' IDs, then the pair's values
CONTACT_VALUES = tuple(c.name for c in contact_columns())
CONTACT_DUMP_COLUMNS = ("id1", "id2") + CONTACT_VALUES


LAB_OUTPUT = ROOT / "decks" / "common" / "lab_output.in"


def thermo_row() -> list[str]:
    """The thermo row's fields, from its one source: the variable thermo_row of
    decks/common/lab_output.in (its fix print writes it, lab_finish.in prints it at the end)."""
    text = LAB_OUTPUT.read_text(encoding="utf-8")
    m = re.search(r"""^variable thermo_row string '"([^"']*)"'$""", text, re.M)
    assert m, f"{LAB_OUTPUT}: no thermo row"
    return m.group(1).split()


def thermo_title() -> list[str]:
    """The thermo table's column names: the title of lab_output.in's fix print."""
    out = LAB_OUTPUT.read_text(encoding="utf-8")
    m = re.search(r"title '# ([^']*)'", out)
    assert m, "lab_output.in: no title of the thermo table"
    return m.group(1).split()


def deck_string(file: str, name: str) -> str:
    """The value of ``variable NAME string "..."`` in decks/common/FILE (the dump columns and
    their names: pcols, pnames in cell_walls.in, cell_periodic.in; cnames in system.in)."""
    path = ROOT / "decks" / "common" / file
    m = re.search(rf'^variable {name}\s+string "([^"]*)"$', path.read_text(encoding="utf-8"), re.M)
    assert m, f"{path}: no variable {name}"
    return m.group(1)


LAW_HEADER = ROOT / "pair_styles" / "src" / "contact_law.h"


def law_fields() -> list[str]:
    """The LawParams fields (= pair_coeff keywords) in the order of TROPDEM_LAW_FIELDS."""
    text = LAW_HEADER.read_text(encoding="utf-8")
    m = re.search(r"#define TROPDEM_LAW_FIELDS\(X\)(.*?)\n\n", text, re.S)
    assert m, f"{LAW_HEADER}: no TROPDEM_LAW_FIELDS"
    return re.findall(r"X\((\w+),", m.group(1))


def table2() -> dict[str, float]:
    """Table 2 as the code holds it (namespace table2 of contact_law.h): NAME_COARSE/NAME_FINE."""
    text = LAW_HEADER.read_text(encoding="utf-8")
    m = re.search(r"namespace table2 \{(.*?)\}", text, re.S)
    assert m, f"{LAW_HEADER}: no namespace table2"
    return {k: float(v) for k, v in
            re.findall(r"constexpr double (\w+) = ([-+0-9.eE]+);", m.group(1))}


CELL_HEADER = ROOT / "pair_styles" / "src" / "fix_tropdem_cell.h"


def cell_enum(name: str) -> dict[str, int]:
    """The enumerators of enum ``name`` (Output, PerAtom) of fix_tropdem_cell.h."""
    text = CELL_HEADER.read_text(encoding="utf-8")
    m = re.search(rf"enum {name} \{{(.*?)\}};", text, re.S)
    assert m, f"{CELL_HEADER}: no enum {name}"
    body = re.sub(r"//[^\n]*", "", m.group(1))
    return {k: int(v) for k, v in re.findall(r"(\w+)\s*=\s*(\d+)", body)}


PHASES_HEADER = ROOT / "pair_styles" / "src" / "compute_contact_phases.h"


class PhaseValue(NamedTuple):
    id: str
    name: str
    unit: str
    meaning: str


def phase_values() -> list[PhaseValue]:
    """compute contact/phases' global vector, in order, from TROPDEM_PHASE_VALUES of
    pair_styles/src/compute_contact_phases.h (c_ph[N] is entry N - 1)."""
    text = PHASES_HEADER.read_text(encoding="utf-8")
    m = re.search(r"#define TROPDEM_PHASE_VALUES\(X\)(.*?)\n\n", text, re.S)
    assert m, f"{PHASES_HEADER}: no TROPDEM_PHASE_VALUES"
    body = m.group(1).replace("\\\n", " ")
    rows = re.findall(r'X\((\w+),\s*"([^"]*)",\s*"([^"]*)",\s*((?:"[^"]*"\s*)+)\)', body)
    assert rows, f"{PHASES_HEADER}: TROPDEM_PHASE_VALUES has no entries"
    return [PhaseValue(i, n, u, "".join(re.findall(r'"([^"]*)"', mean))) for i, n, u, mean in rows]
