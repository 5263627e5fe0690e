"""fix tropdem/cell targets from equal-style variables that use computes.

The fix schedules the computes for the next step only when its variable used one (a strain path
of time alone schedules nothing, so thermo's pressure compute does not tally the virial at every
step). A variable that uses computes whose values must be tallied on their step (thermo's
potential energy and pressure) must still run, and give the run of the same target without them.
"""
from tests.helpers.lmprun import run_lmp, thermo_table
from tests.plugin.test_cell_errors import BOX, deck

TAIL = """thermo 50
thermo_style custom step f_cell[9] f_cell[3] f_cell[4] f_cell[13]
thermo_modify format float %.17g
"""


def run(tmp_path, name, variable):
    after = (f"variable s equal {variable}\nvariable e equal 2e-3*step/200\n"
             "fix_modify cell xy stress v_s z strain v_e\n" + TAIL)
    run_lmp(deck(BOX, after=after, run="run 200"), tmp_path / name)
    return thermo_table(tmp_path / name / "log.lammps")


def test_variables_with_tallied_computes_run_and_change_nothing(tmp_path):
    plain = run(tmp_path, "plain", "2e4")
    used = run(tmp_path, "computes", "2e4+0*c_thermo_pe+0*c_thermo_press")
    assert len(plain["Step"]) == 5
    for k in plain:
        assert (plain[k] == used[k]).all(), k
