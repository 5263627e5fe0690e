"""Each plugin style checks what it needs when it is defined and stops with an ERROR naming it
(a deck without 'atom_modify map array' used to segfault at contact_registry)."""
import pytest

from tests.helpers.lmprun import error_line, run_lmp

BOX = """units {units}
atom_style {style}
{map}
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
"""
PAIR = "pair_style granular/tropdem\npair_coeff * *\n"


@pytest.mark.parametrize("setup, command, words", [
    (dict(map=""), PAIR, "atom_modify map array"),
    (dict(map=""), "compute ph all contact/phases\n", "atom_modify map array"),
    (dict(), "contact_registry record\n", "requires pair_style granular/tropdem"),
    (dict(), "compute ph all contact/phases\n", "requires pair_style granular/tropdem"),
    (dict(), "compute cl all contact/local\n", "requires pair_style granular/tropdem"),
    (dict(style="atomic"), PAIR, "requires atom_style sphere"),
    (dict(style="atomic"), "fix cell all tropdem/cell box auto\n", "requires atom_style sphere"),
    (dict(units="lj"), PAIR, "requires 'units si'"),
    (dict(units="metal"), "fix cell all tropdem/cell box auto\n", "requires 'units si'"),
    (dict(units="metal"), "tropdem_packing p.data n 10\n", "requires 'units si'"),
])
def test_missing_requirement_is_an_error(tmp_path, setup, command, words):
    values = dict(units="si", style="sphere", map="atom_modify map array")
    values.update(setup)
    script = command if command.startswith("tropdem_packing") else BOX.format(**values) + command
    if command.startswith("tropdem_packing"):
        script = f"units {values['units']}\n" + command
    proc = run_lmp(script + "run 0\n", tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode == 1 and line.startswith("ERROR") and words in line, proc.stdout[-1500:]


def test_contact_registry_before_the_box(tmp_path):
    proc = run_lmp("units si\natom_style sphere\ncontact_registry record\n", tmp_path, check=False)
    assert "before the simulation box" in error_line(proc)
