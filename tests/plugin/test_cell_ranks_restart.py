"""fix tropdem/cell on 1 and 2 MPI ranks, and across a restart file.

Drained-triaxial start with wall friction (mu 0.3): x, y servoed to 100 kPa, z at 0.5 /s.
- 1 vs 2 ranks: the same run, decomposed differently, sums forces in a different order; the
  round-off differences grow (a granular packing is chaotic), so the comparison is over 1000
  steps, where they stay far below 1e-7 of the stresses (measured ~1e-11).
- restart: run N1 steps, write_restart, run N2 more; a second job reads the restart with the
  fix re-defined by ID and style only (no modes given: they come from the file) and runs N2:
  its output must be the first job's (bit for bit is measured on one rank; 1e-12 asked).
"""
import numpy as np
import pytest

from tests.helpers.cellsample import VEC, compacted_sample, restart_script, thermo_line
from tests.helpers.lmprun import run_lmp, thermo_table

KEYS = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi", "sxx", "syy", "szz", "ea", "nc"]
SHEAR = "reference xy stress 100e3 z strain rate 0.5 mu 0.3"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    return compacted_sample(tmp_path_factory)


def table(log):
    t = thermo_table(log)
    return {k: t[f"f_cell[{VEC[k]}]"] for k in KEYS}, t["Step"]


def test_one_and_two_ranks_give_the_same_wall_stresses(tmp_path, sample):
    body = f"fix_modify cell {SHEAR}\n{thermo_line(KEYS, every=100)}run 1000\n"
    out = {}
    for n in (1, 2):
        run_lmp(restart_script(sample, body), tmp_path / f"np{n}", nprocs=n)
        out[n] = table(tmp_path / f"np{n}" / "log.lammps")[0]
    # the shear did load the walls
    assert out[1]["szz"][-1] > 1.2 * out[1]["szz"][0]
    for k in KEYS:
        np.testing.assert_allclose(out[2][k], out[1][k], rtol=1e-7, atol=0, err_msg=k)


def sheared_with_restart(tmp_path, sample, steps):
    """The sample sheared 2 x steps with a restart file written half way (mid.restart); the
    rows of the whole run and their steps."""
    first = f"""fix_modify cell {SHEAR}
{thermo_line(KEYS, every=100)}
run {steps}
write_restart mid.restart
run {steps}
"""
    run_lmp(restart_script(sample, first), tmp_path, name="in.first")
    return table(tmp_path / "log.lammps")


def continued(tmp_path, folder, steps, nprocs=1):
    """The rows of mid.restart continued for steps in tmp_path / folder."""
    run_lmp(restart_script(tmp_path / "mid.restart", f"{thermo_line(KEYS, every=100)}run {steps}\n"),
            tmp_path / folder, nprocs=nprocs)
    return table(tmp_path / folder / "log.lammps")


def test_restart_continues_the_same_run(tmp_path, sample):
    ref, ref_steps = sheared_with_restart(tmp_path, sample, 1500)
    got, steps = continued(tmp_path, "second", 1500)
    assert np.array_equal(steps, ref_steps)
    for k in KEYS:
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-12, atol=0, err_msg=k)
    # the restored mode kept straining z at the same rate from the same reference
    assert got["ea"][-1] == pytest.approx(0.5 * 3000 * 1e-6, rel=1e-9)


def test_restart_read_on_two_ranks(tmp_path, sample):
    """A restart written on one rank continues on two (to the rank tolerance above)."""
    ref, _ = sheared_with_restart(tmp_path, sample, 500)
    got, _ = continued(tmp_path, "np2", 500, nprocs=2)
    for k in KEYS:
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-7, atol=0, err_msg=k)
