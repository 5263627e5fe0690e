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


def test_restart_continues_the_same_run(tmp_path, sample):
    first = f"""fix_modify cell {SHEAR}
{thermo_line(KEYS, every=100)}
run 1500
write_restart mid.restart
run 1500
"""
    run_lmp(restart_script(sample, first), tmp_path, name="in.first")
    ref, ref_steps = table(tmp_path / "log.lammps")
    second = f"""{thermo_line(KEYS, every=100)}
run 1500
"""
    run_lmp(restart_script(tmp_path / "mid.restart", second), tmp_path / "second")
    got, steps = table(tmp_path / "second" / "log.lammps")
    assert np.array_equal(steps, ref_steps)
    for k in KEYS:
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-12, atol=0, err_msg=k)
    # the restored mode kept straining z at the same rate from the same reference
    assert got["ea"][-1] == pytest.approx(0.5 * 3000 * 1e-6, rel=1e-9)


def test_restart_read_on_two_ranks(tmp_path, sample):
    """A restart written on one rank continues on two (to the rank tolerance above)."""
    first = f"""fix_modify cell {SHEAR}
{thermo_line(KEYS, every=100)}
run 500
write_restart mid.restart
run 500
"""
    run_lmp(restart_script(sample, first), tmp_path, name="in.first")
    ref, _ = table(tmp_path / "log.lammps")
    run_lmp(restart_script(tmp_path / "mid.restart", f"{thermo_line(KEYS, every=100)}run 500\n"),
            tmp_path / "np2", nprocs=2)
    got, _ = table(tmp_path / "np2" / "log.lammps")
    for k in KEYS:
        np.testing.assert_allclose(got[k], ref[k], rtol=1e-7, atol=0, err_msg=k)
