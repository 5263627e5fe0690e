"""Which LAMMPS boundaries the walls of fix tropdem/cell work with (doc/fix_tropdem_cell.md).

The loose packing's data box is 0..L with spheres sticking out of it, so `box auto` puts the
walls outside the data box. Shrink-wrapped boxes (`m`, `s`) follow the atoms and work on 1 and
2 ranks, also when the lateral walls then move outwards (extension); a fixed box (`f`) must
contain the walls: the data box is refused at set-up, a box enlarged with change_box works.
"""
import pytest

from tests.helpers.cellsample import PREAMBLE, RUN_SETTINGS, cell, loose_data, thermo_line
from tests.helpers.lmprun import error_line, run_lmp, thermo_table


def deck(data, boundary, enlarge=""):
    return PREAMBLE.format(boundary=boundary) + f"""read_data {data}
{enlarge}
pair_style granular/tropdem phase coarse
pair_coeff * *
{RUN_SETTINGS}
fix cell all tropdem/cell box auto xyz stress 1e5 vmax 0.5
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
run 6000
fix_modify cell reference xy strain rate -2 z strain rate 2
{thermo_line(["xlo", "xhi", "ex", "ea"], extra="atoms xlo xhi", every=500)}
run 3000
"""


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.slow)])
@pytest.mark.parametrize("boundary", ["m m m", "s s s"])
def test_shrink_wrapped_box_follows_the_walls(tmp_path_factory, tmp_path, boundary, nprocs):
    run_lmp(deck(loose_data(tmp_path_factory), boundary), tmp_path, nprocs=nprocs)
    log = tmp_path / "log.lammps"
    t = thermo_table(log)
    assert t["Atoms"][-1] == 300
    # lateral extension at 2 /s over 3000 steps (engineering, from the reference)
    assert cell(log, "ex")[-1] == pytest.approx(-2 * 3000e-6, rel=1e-9)
    assert cell(log, "ea")[-1] == pytest.approx(2 * 3000e-6, rel=1e-9)
    if boundary == "s s s":
        # the box wraps the atom centres, which stayed between the walls
        assert cell(log, "xlo")[-1] <= t["Xlo"][-1] and t["Xhi"][-1] <= cell(log, "xhi")[-1]


def test_fixed_box_must_contain_the_walls(tmp_path_factory, tmp_path):
    data = loose_data(tmp_path_factory)
    proc = run_lmp(deck(data, "f f f"), tmp_path / "tight", check=False)
    assert "outside the simulation box" in error_line(proc), error_line(proc)
    enlarge = "change_box all x delta -0.01 0.01 y delta -0.01 0.01 z delta -0.01 0.01"
    run_lmp(deck(data, "f f f", enlarge), tmp_path / "large")
    t = thermo_table(tmp_path / "large" / "log.lammps")
    assert t["Atoms"][-1] == 300
