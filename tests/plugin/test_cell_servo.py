"""Stress servo of fix tropdem/cell on a 300-sphere sample (radii 2-5 mm, coarse contacts).

Targets are the numbers given in the inputs; "holds within 1 %" is the time average of the
wall stress over the last quarter of a hold; the overshoot of a step change of target is the
largest excursion of the instantaneous wall stress beyond the new target, as a fraction of the
step (a servo that overshoots by more than 5 % of the step fails).
"""
import numpy as np
import pytest

from tests.helpers.cellsample import P0, cell, compacted_sample, restart_script, thermo_line
from tests.helpers.lmprun import run_lmp, thermo_table


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    return compacted_sample(tmp_path_factory)


def hold(tmp_path, sample, modify, nsteps, every=100, extra=""):
    body = f"""{extra}
fix_modify cell {modify}
{thermo_line(["sxx", "syy", "szz"], every=every)}
run {nsteps}
"""
    run_lmp(restart_script(sample, body), tmp_path)
    log = tmp_path / "log.lammps"
    return {k: cell(log, k) for k in ("sxx", "syy", "szz")}


def test_compacted_sample_holds_isotropic_target(tmp_path, sample):
    s = hold(tmp_path, sample, f"xyz stress {P0}", 8000)
    for k in ("sxx", "syy", "szz"):
        tail = s[k][len(s[k]) * 3 // 4:]
        assert abs(tail.mean() / P0 - 1) < 0.01, (k, tail.mean())


def test_anisotropic_hold_within_one_percent(tmp_path, sample):
    """sigma_3 = 100 kPa on x and y, sigma_1 = 150 kPa on z, held 20000 steps."""
    target = {"sxx": 100e3, "syy": 100e3, "szz": 150e3}
    s = hold(tmp_path, sample, "xy stress 100e3 z stress 150e3", 20000)
    for k, t in target.items():
        tail = s[k][len(s[k]) * 3 // 4:]
        assert abs(tail.mean() / t - 1) < 0.01, (k, tail.mean(), t)


@pytest.mark.parametrize("new", [200e3, 50e3])
def test_step_change_without_overshoot(tmp_path, sample, new):
    """Isotropic step 100 kPa -> new; every wall pair must approach it from one side."""
    s = hold(tmp_path, sample, f"xyz stress {new}", 10000, every=10)
    step = new - P0
    for k in ("sxx", "syy", "szz"):
        excursion = (s[k] - new) / step          # > 0: beyond the new target
        assert excursion.max() <= 0.05, (k, excursion.max())
        tail = s[k][len(s[k]) * 3 // 4:]
        assert abs(tail.mean() / new - 1) < 0.01, (k, tail.mean())
        # it reacts: more than half of the step within the first 200 steps
        assert ((s[k][:21] - P0) / step).max() > 0.5, k


def test_variable_target_is_the_number_target(tmp_path, sample):
    """An equal-style variable of constant value gives bit-for-bit the run with the number."""
    a = hold(tmp_path / "num", sample, "xy stress 80e3 z stress 120e3", 2000)
    b = hold(tmp_path / "var", sample, "xy stress v_s3 z stress v_s1", 2000,
             extra="variable s3 equal 80e3\nvariable s1 equal 40e3*3")
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def test_ramped_target_is_followed(tmp_path, sample):
    """z target ramps 100 -> 200 kPa over 10000 steps: the wall stress follows the ramp."""
    s = hold(tmp_path, sample, "z stress v_ramp", 10000,
             extra=f"variable ramp equal {P0}+{P0}*elapsed/10000")
    steps = np.arange(len(s["szz"])) * 100
    target = P0 + P0 * steps / 10000
    # lag of a proportional servo on a creeping sample: a few per cent of the ramp at most
    assert np.all(np.abs(s["szz"][10:] - target[10:]) < 0.05 * P0)
    assert s["szz"][-1] == pytest.approx(2 * P0, rel=0.02)


def test_vector_in_variables_and_fix_ave_time(tmp_path, sample):
    """The cell vector feeds equal-style variables and fix ave/time (intensive, every step)."""
    body = f"""fix_modify cell xy stress 100e3 z stress 150e3
variable k equal f_cell[7]/f_cell[9]
fix avg all ave/time 10 100 1000 f_cell[9] v_k file avg.txt format " %.17g"
thermo 10
thermo_style custom step f_cell[7] f_cell[9] v_k
thermo_modify format float %.17g
run 3000
"""
    run_lmp(restart_script(sample, body), tmp_path)
    t = thermo_table(tmp_path / "log.lammps")
    assert np.allclose(t["v_k"], t["f_cell[7]"] / t["f_cell[9]"], rtol=1e-14)
    step = t["Step"].astype(int)
    avg = np.loadtxt(tmp_path / "avg.txt", ndmin=2)
    assert len(avg) == 3
    for end, a_szz, a_k in avg:
        # fix ave/time 10 100 1000: mean of the values at end-990, ..., end
        window = (step > end - 1000) & (step <= end)
        assert window.sum() == 100
        assert a_szz == pytest.approx(t["f_cell[9]"][window].mean(), rel=1e-12)
        assert a_k == pytest.approx(t["v_k"][window].mean(), rel=1e-12)
