"""Every copy of a layout agrees with its one source (a drift between them fails here).

Contact values: pair_styles/src/contact_columns.h (read by tests/helpers/layouts.py); the thermo row:
the variable thermo_row of decks/common/lab_output.in (the title of its fix print names the
columns tropdem-post reads);
compute contact/phases' vector: TROPDEM_PHASE_VALUES of pair_styles/src/compute_contact_phases.h.
"""
from __future__ import annotations

import re

from tests.helpers.layouts import (CONTACT_DUMP_COLUMNS, CONTACT_VALUES, ROOT, contact_columns,
                                   thermo_row, cell_enum, deck_string, law_fields, phase_values,
                                   table2, thermo_title)

import tropdem_post.contacts as contacts


def test_contact_table_is_read():
    cols = contact_columns()
    assert len(cols) == 20 and cols[0].name == "phase" and cols[-1].name == "dz"
    assert len(set(CONTACT_VALUES)) == len(CONTACT_VALUES)
    header = (ROOT / "pair_styles/src/contact_columns.h").read_text(encoding="utf-8")
    enum = re.findall(r"^\s*COL_(\w+)", header, re.M)
    assert [e.lower() for e in enum] == list(CONTACT_VALUES), "enum ContactColumn vs the table"


def test_deck_colnames():
    text = deck_string("system.in", "cnames")
    pairs = re.findall(r"colname\s+(\d+)\s+(\S+)", text)
    assert [int(k) for k, _ in pairs] == list(range(1, len(CONTACT_DUMP_COLUMNS) + 1))
    assert tuple(n for _, n in pairs) == CONTACT_DUMP_COLUMNS


def test_post_processor_columns():
    assert set(contacts.NEEDED) | set(contacts.OPTIONAL) == set(CONTACT_DUMP_COLUMNS)
    assert not set(contacts.NEEDED) & set(contacts.OPTIONAL)
    readme = (ROOT / "postprocess/README.md").read_text(encoding="utf-8")
    m = re.search(r"\| contact dump \|.*?\| `([^`]*)`; optional `([^`]*)` \|", readme)
    assert m, "postprocess/README.md: no contact dump row"
    assert m.group(1).split() == list(contacts.NEEDED)
    assert m.group(2).split() == list(contacts.OPTIONAL)


def manual_rows(page: str, unit: str = r"\S+") -> tuple[str, list[tuple[int, str, str, str]]]:
    """A manual page's text and its value table's rows: (position, name, meaning, unit)."""
    text = (ROOT / "pair_styles/doc" / page).read_text(encoding="utf-8")
    rows = re.findall(rf"^\| (\d+) \| `(\w+)` \| (.*?) \| ({unit}) \|$", text, re.M)
    return text, [(int(k), n, mean, u) for k, n, mean, u in rows]


def test_pair_manual_table():
    text, rows = manual_rows("pair_granular_tropdem.md", r"\S+(?: m)?")
    assert rows == [(k + 1, c.name, c.meaning, c.unit) for k, c in enumerate(contact_columns())]
    assert f"{len(CONTACT_VALUES)} extra values `p1`…`p{len(CONTACT_VALUES)}`" in text


def test_compute_manual_list():
    text = (ROOT / "pair_styles/doc/compute_contact_local.md").read_text(encoding="utf-8")
    m = re.search(r"\| 3–(\d+) \| the (\d+) extra values of the pair's `single\(\)`: ([^(]*) \(", text)
    assert m, "compute_contact_local.md: no row of the pair's values"
    assert int(m.group(1)) == len(CONTACT_DUMP_COLUMNS)
    assert int(m.group(2)) == len(CONTACT_VALUES)
    assert [w.strip() for w in m.group(3).split(",")] == list(CONTACT_VALUES)
    assert f"{len(CONTACT_DUMP_COLUMNS)} columns" in text


def test_thermo_row_written_once():
    fields = thermo_row()
    names = thermo_title()
    assert len(fields) == len(names) and len(set(names)) == len(names)
    assert all(f.startswith("$(") and f.endswith(")") for f in fields)
    # the row is written in lab_output.in only (the variable thermo_row): its fix print and
    # lab_finish.in's last row use the variable, no deck file copies the row
    head = " ".join(fields[:3])
    copies = [p.relative_to(ROOT).as_posix() for p in sorted((ROOT / "decks").rglob("*.in"))
              if head in p.read_text(encoding="utf-8")]
    assert copies == ["decks/common/lab_output.in"], copies
    output = (ROOT / "decks/common/lab_output.in").read_text(encoding="utf-8")
    assert re.search(r"^fix table all print \$\{thermo_every\} \$\{thermo_row\} ", output, re.M)
    finish = (ROOT / "decks/common/lab_finish.in").read_text(encoding="utf-8")
    assert '"print ${thermo_row} append ${rundir}/thermo.txt screen no"' in finish


def test_thermo_names_of_the_tests():
    # the synthetic run folders write the deck's columns in the deck's order
    from tests.helpers.runfolders import THERMO_COLS
    synth = THERMO_COLS.split()
    assert thermo_title()[:len(synth)] == synth


def test_thermo_header_in_the_deck_manual():
    text = (ROOT / "decks/README.md").read_text(encoding="utf-8")
    m = re.search(r"`thermo\.txt` with the header\s+`# ([^`]*)`", text)
    assert m, "decks/README.md: no thermo.txt header"
    assert m.group(1).split() == thermo_title()


def test_law_keywords_in_the_manual():
    # the pair's keyword table lists the LawParams fields in their order, with Table 2 defaults
    text = (ROOT / "pair_styles/doc/pair_granular_tropdem.md").read_text(encoding="utf-8")
    rows = re.findall(r"^\| `(\w+)` \| [^|]* \| [^|]* \| (\S+) \| (\S+) \|$", text, re.M)
    assert [r[0] for r in rows] == law_fields()
    t2 = table2()
    for name, coarse, fine in rows:
        for value, phase in ((coarse, "COARSE"), (fine, "FINE")):
            key = f"{name.upper()}_{phase}"
            if key in t2:
                assert float(value) == t2[key], f"manual {name} {phase.lower()}: {value}"
            else:    # no Table 2 value: the field's initial value (or "–": fine only)
                assert value in ("0", "–"), f"manual {name} {phase.lower()}: {value}"


def test_table2_in_the_decks():
    text = (ROOT / "decks/common/defaults.in").read_text(encoding="utf-8")
    deck = {k: float(v) for k, v in re.findall(r"^variable\s+(\w+)\s+index\s+(\S+)", text, re.M)
            if re.fullmatch(r"[-+0-9.eE]+", v)}
    names = {"EMOD_COARSE": "emod_c", "KRATIO_COARSE": "kratio_c", "MU_COARSE": "mu_c",
             "MUR_COARSE": "mur_c", "EMOD_FINE": "emod_f", "KRATIO_FINE": "kratio_f",
             "MU_FINE": "mu_f", "MUR_FINE": "mur_f", "F0_FINE": "f0", "D0_FINE": "d0"}
    t2 = table2()
    assert set(t2) == set(names)
    for key, var in names.items():
        assert deck[var] == t2[key], f"defaults.in {var} = {deck[var]}, Table 2 {key} = {t2[key]}"


def test_wall_default_in_the_manual():
    text = (ROOT / "pair_styles/doc/fix_tropdem_cell.md").read_text(encoding="utf-8")
    m = re.search(r"^\| `emod` \| .* \| Pa \| (\S+) \(coarse E_mod, Table 2\) \|$", text, re.M)
    assert m and float(m.group(1)) == table2()["EMOD_COARSE"]


def test_cell_vector_in_the_decks_and_the_manual():
    out = cell_enum("Output")
    # decks/common/cell_walls.in: the thermo variables of the wall cell (1-based f_cell[N])
    text = (ROOT / "decks/common/cell_walls.in").read_text(encoding="utf-8")
    deck = {v: int(n) for v, n in re.findall(r"^variable\s+(\w+)\s+equal\s+f_cell\[(\d+)\]", text, re.M)}
    expect = {"sxx": out["OUT_SIGMA"], "syy": out["OUT_SIGMA"] + 1, "szz": out["OUT_SIGMA"] + 2,
              "ea": out["OUT_EA"], "ev": out["OUT_EV"], "vol": out["OUT_VOLUME"], "e": out["OUT_E"],
              "p": out["OUT_P"], "q": out["OUT_Q"], "inum": out["OUT_INUM"], "ex": out["OUT_EX"],
              "ey": out["OUT_EY"]}
    assert deck == {k: v + 1 for k, v in expect.items()}
    # the manual's table: each row starts at the enumerator + 1, and the rows cover 1..NVECTOR
    doc = (ROOT / "pair_styles/doc/fix_tropdem_cell.md").read_text(encoding="utf-8")
    table = doc[doc.index("| index | value | units |"):].split("\n\n")[0]
    rows = {}
    covered = []
    for spec, text in re.findall(r"^\| ([\d–, ]+) \| ([^|]*)", table, re.M):
        nums = [int(x) for x in re.split(r"[–, ]+", spec.strip())]
        span = list(range(nums[0], nums[-1] + 1))
        covered += span
        rows[text.strip()] = nums[0]
    assert covered == list(range(1, out["NVECTOR"] + 1))
    starts = {"wall positions": "OUT_WALL", "σ_xx, σ_yy, σ_zz": "OUT_SIGMA", "ε_a": "OUT_EA",
              "ε_v": "OUT_EV", "V = L_x": "OUT_VOLUME", "void ratio": "OUT_E", "p = ": "OUT_P",
              "q = ": "OUT_Q", "inertial number": "OUT_INUM", "ε_x, ε_y": "OUT_EX",
              "dL_x/dt": "OUT_RATE", "normal force of the balls": "OUT_WFORCE",
              "number of ball–wall contacts": "OUT_NCONTACT"}
    for words, enum in starts.items():
        (first,) = [n for text, n in rows.items() if text.startswith(words)]
        assert first == out[enum] + 1, f"manual row {words!r} starts at {first}, {enum} = {out[enum]}"


def test_cell_per_atom_columns_in_the_decks():
    pa = cell_enum("PerAtom")
    text = deck_string("cell_walls.in", "pnames")
    names = dict((int(k), n) for k, n in re.findall(r"colname (\d+) (\w+)", text))
    # the columns: the 12 particle ones, then fix tropdem/cell's per-atom array
    assert deck_string("cell_walls.in", "pcols").split() == \
        deck_string("cell_periodic.in", "pcols").split() + ["f_cell[*]"]
    assert deck_string("cell_periodic.in", "pnames") == ""
    first = min(names)        # f_cell[*] follows the 12 particle columns
    assert first == 13 and len(names) == pa["NPERATOM"]
    assert names[first + pa["PA_FORCE"]] == "wfx"
    assert names[first + pa["PA_VIRIAL"]] == "wvxx"
    assert names[first + pa["PA_NWALL"]] == "nwall"
    from tropdem_post.stress import WALL_CONTACTS, WALL_FORCE, WALL_VIRIAL
    assert [names[first + k] for k in range(pa["NPERATOM"])] == \
        [*WALL_FORCE, *WALL_VIRIAL, WALL_CONTACTS]


# the decks' summary keys (sample_save.in, lab_finish.in) of compute contact/phases' values
PHASE_SUMMARY_KEYS = {"contacts_coarse": "nc", "contacts_fine": "nf", "contacts_attraction": "ngap",
                      "registry_pairs": "nreg", "rattlers": "nr", "fine_fraction": "fine_fraction",
                      "Z": "z", "Z_coarse": "zc", "Z_fine": "zf", "Zm": "zm", "Zm_coarse": "zmc",
                      "Zm_fine": "zmf", "A": "a", "A_coarse": "ac", "A_fine": "af",
                      "p_coarse": "pc", "p_fine": "pf", "p_walls": "pw", "share_p_coarse": "spc"}
# deck variables made of them
PHASE_DECK_VARIABLES = {"f_trial": ["fine_fraction"], "ncontact": ["nc", "nf"]}
C_PH = re.compile(r"c_ph\[(\d+)\]")


def test_phase_table_is_read():
    vals = phase_values()
    assert len(vals) == 27 and vals[0].name == "nc" and vals[-1].name == "sqf"
    assert len({v.name for v in vals}) == len(vals) and len({v.id for v in vals}) == len(vals)
    src = (ROOT / "pair_styles/src/compute_contact_phases.cpp").read_text(encoding="utf-8")
    assert not re.search(r"vector\[\d", src), "compute_contact_phases.cpp: vector filled by number"
    filled = set(re.findall(r"vector\[(PH_\w+)\]", src))
    for first in ("PH_Z", "PH_ZM"):    # all / coarse / fine in a loop (static_assert: consecutive)
        assert f"vector[{first} + k]" in src
        filled |= {first, first + "C", first + "F"}
    # p, q of coarse, fine, walls and the shares of coarse, fine: in loops (static_assert)
    assert "vector[PH_PC + 2 * k]" in src and "vector[PH_PC + 2 * k + 1]" in src
    filled |= {"PH_PC", "PH_QC", "PH_PF", "PH_QF", "PH_PW", "PH_QW"}
    assert "vector[PH_SPC + k]" in src and "vector[PH_SPF + k]" in src
    filled |= {"PH_SPC", "PH_SQC", "PH_SPF", "PH_SQF"}
    assert filled == {f"PH_{v.id}" for v in vals}


def test_phase_values_in_the_thermo_row():
    names = [v.name for v in phase_values()]
    used = 0
    for field, title in zip(thermo_row(), thermo_title()):
        m = C_PH.search(field)
        if m:
            used += 1
            assert names[int(m.group(1)) - 1] == title, f"thermo column {title!r} reads {field}"
    assert used == 20


def test_phase_values_in_the_decks():
    """Every c_ph[N] of the decks outside the thermo row is checked: a summary key, a named
    variable or a log-only thermo_style column."""
    names = [v.name for v in phase_values()]
    checked = 0
    for path in sorted((ROOT / "decks").rglob("*.in")):
        for line in path.read_text(encoding="utf-8").splitlines():
            if "c_ph[" not in line or line.lstrip().startswith("#"):
                continue
            if line.startswith("variable thermo_row string"):    # the thermo row: checked above
                continue
            where = f"{path.relative_to(ROOT)}: {line.strip()}"
            idx = [int(k) for k in C_PH.findall(line)]
            assert all(1 <= k <= len(names) for k in idx), where
            keyed = re.findall(r"(\w+) \$\(c_ph\[(\d+)\]", line)
            var = re.match(r"\s*variable\s+(\w+)\s+equal", line)
            if var:
                assert [names[k - 1] for k in idx] == PHASE_DECK_VARIABLES[var.group(1)], where
            elif keyed:
                assert len(keyed) == len(idx), where
                for key, k in keyed:
                    assert PHASE_SUMMARY_KEYS[key] == names[int(k) - 1], where
            else:    # the log's thermo columns, named c_ph[N] there
                assert "thermo_style custom" in line, f"unchecked use of c_ph: {where}"
            checked += len(idx)
    assert checked >= 25


def test_phase_manual_table():
    text, rows = manual_rows("compute_contact_phases.md")
    assert rows == [(k + 1, v.name, v.meaning, v.unit) for k, v in enumerate(phase_values())]
    assert f"A global vector of {len(rows)} values" in text
