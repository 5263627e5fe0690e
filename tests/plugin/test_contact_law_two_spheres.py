"""Every branch of the contact law on two spheres of unequal radii, through LAMMPS.

Expectations come from the seed paper's equations worked by hand (docs/model.md §3-4), not from
the plugin's code: K_n from Eq. 2, caps from Eqs. 4 and 7, attraction from Eq. 9.
"""
import math

import numpy as np
import pytest

from tests.helpers.lmprun import read_atom_dump, run_lmp
from tests.helpers.twospheres import (D0, EMOD_C, EMOD_F, F0, MU_C, MUR_C, MUR_F, kn, rm, run_two, script)

RI, RJ = 5e-3, 2e-3        # unequal radii: r = min = RJ in Eq. 2
STILL = "fix m1 s1 move linear 0 0 0\nfix m2 s2 move linear 0 0 0"


def test_overlap_normal_force(tmp_path):
    delta = 2e-5
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ - delta, motion=STILL, nsteps=0)
    _, c = rows[0]
    k = EMOD_C * math.pi * RJ ** 2 / (RI + RJ)
    assert c["phase"] == 1
    assert c["gap"] == pytest.approx(-delta, rel=1e-9)
    assert c["fn"] == pytest.approx(k * delta, rel=1e-9)
    # repulsion: force on sphere 1 (at the origin) along -x
    assert c["fx"] == pytest.approx(-k * delta, rel=1e-9)
    assert abs(c["fy"]) < 1e-12 and abs(c["fz"]) < 1e-12
    frames = read_atom_dump(tmp_path / "atoms.dump")
    f = frames[0][1]
    assert f["fx"][0] == pytest.approx(-k * delta, rel=1e-9)
    assert f["fx"][1] == pytest.approx(k * delta, rel=1e-9)


@pytest.mark.parametrize("frac", [0.05, 0.3, 0.6, 0.9])
def test_attraction_only_in_gap(tmp_path, frac):
    gap = frac * D0
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ + gap, motion=STILL, nsteps=0,
                   phase="fine")
    _, c = rows[0]
    expect = F0 * (1.0 - gap / D0)                    # Eq. 9
    assert c["phase"] == 2
    assert c["fn"] == 0.0
    assert c["fa"] == pytest.approx(expect, rel=1e-9)
    assert c["fx"] == pytest.approx(expect, rel=1e-9)  # pulls sphere 1 towards +x
    assert c["ft"] == 0.0 and c["mr"] == 0.0


def test_nothing_beyond_d0_and_no_attraction_for_coarse(tmp_path):
    """No force beyond D0 (fine) nor in a gap (coarse), read from the atoms' forces, which are
    dumped whether or not a contact row exists; the control just inside D0 must attract, so
    the check cannot pass by dumping nothing."""
    cases = (("a", "fine", 1.05 * D0, 0.0), ("b", "coarse", 0.5 * D0, 0.0),
             ("control", "fine", 0.95 * D0, F0 * 0.05))
    for sub, phase, gap, expect in cases:
        run_two(tmp_path / sub, ri=RI, rj=RJ, xj=RI + RJ + gap, motion=STILL, nsteps=0,
                phase=phase)
        frames = read_atom_dump(tmp_path / sub / "atoms.dump")
        f = frames[0][1]
        assert len(f["fx"]) == 2
        assert f["fx"][0] == pytest.approx(expect, rel=1e-9, abs=0.0), sub
        assert f["fx"][1] == pytest.approx(-expect, rel=1e-9, abs=0.0), sub


def test_fine_overlap_adds_f0_to_linear_force(tmp_path):
    delta = 1e-5
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ - delta, motion=STILL, nsteps=0,
                   phase="fine")
    _, c = rows[0]
    k = EMOD_F * math.pi * RJ ** 2 / (RI + RJ)
    assert c["fn"] == pytest.approx(k * delta, rel=1e-9)
    assert c["fa"] == pytest.approx(F0, rel=1e-12)
    assert c["fx"] == pytest.approx(-k * delta + F0, rel=1e-9)


def test_sliding_reaches_coulomb_cap(tmp_path):
    """Sphere 2 slides along +y at constant speed: f_s grows by K_s v dt per step up to mu f_n."""
    delta, v, dt = 2e-5, 0.05, 1e-6
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move linear 0 {v} 0"
    k = kn(EMOD_C, RI, RJ)
    cap = MU_C * k * delta
    nstick = cap / (k * v * dt)                       # K_s = K_n (kratio 1)
    nsteps = int(1.5 * nstick)
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ - delta, motion=motion, nsteps=nsteps, dt=dt)
    ft = np.array([c["fty"] for _, c in rows[1:]])
    slide = np.array([c["slide"] for _, c in rows[1:]])
    fn = np.array([c["fn"] for _, c in rows[1:]])
    # the normal force stays K_n delta (motion is tangential; the gap grows only at 2nd order)
    assert fn[0] == pytest.approx(k * delta, rel=1e-6)
    # initial slope: spring force on sphere 1 along +y (sphere 2 drags it)
    assert ft[0] == pytest.approx(k * v * dt, rel=1e-6)
    assert ft[9] == pytest.approx(10 * k * v * dt, rel=1e-5)
    first_slide = int(np.argmax(slide > 0)) + 1
    assert abs(first_slide - nstick) <= 2
    ftmag = np.array([c["ft"] for _, c in rows[1:]])   # the tangent plane tilts as 2 moves
    assert ftmag[-1] == pytest.approx(MU_C * fn[-1], rel=1e-9)
    assert slide[-1] == 1.0 and slide[: int(nstick) - 2].max() == 0.0


def test_rolling_slope_cap_and_equal_opposite_moments(tmp_path):
    """Sphere 2 spins about y in place (fix move rotate); with mu = 0 no shear force acts, so
    the moment is the rolling moment alone: slope K_r omega dt, cap mu_r f_n R_m (Eqs. 5-7)."""
    delta, dt, period = 2e-5, 1e-6, 0.05
    omega = 2 * math.pi / period
    xj = RI + RJ - delta
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move rotate {xj!r} 0 0 0 1 0 {period}"
    k = kn(EMOD_C, RI, RJ)
    kr = k * rm(RI, RJ) ** 2
    cap = MUR_C * k * delta * rm(RI, RJ)
    nroll = cap / (kr * omega * dt)
    nsteps = int(1.3 * nroll)
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=xj, motion=motion, nsteps=nsteps, dt=dt,
                   coeff="coarse mu 0", every=1)
    mry = np.array([c["mry"] for _, c in rows[1:]])
    rslip = np.array([c["rslip"] for _, c in rows[1:]])
    # moment on sphere 1 along +y: sphere 2's rotation relative to 1 drags it along
    assert mry[0] == pytest.approx(kr * omega * dt, rel=1e-6)
    half = int(nroll / 2)
    assert mry[half - 1] == pytest.approx(half * kr * omega * dt, rel=1e-6)
    first = int(np.argmax(rslip > 0)) + 1
    assert abs(first - nroll) <= 2
    assert mry[-1] == pytest.approx(cap, rel=1e-9)
    frames = read_atom_dump(tmp_path / "atoms.dump")
    for step, f in frames[1::50]:
        t1, t2 = f["c_tq[2]"][0], f["c_tq[2]"][1]
        assert t1 == pytest.approx(-t2, rel=1e-12, abs=1e-18)   # equal and opposite couples
        assert abs(t1) > 0


def test_twist_gives_no_moment(tmp_path):
    delta, period = 2e-5, 0.05
    xj = RI + RJ - delta
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move rotate {xj!r} 0 0 1 0 0 {period}"
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=xj, motion=motion, nsteps=200)
    for _, c in rows[1:]:
        assert c["mr"] == 0.0 and c["ft"] == 0.0
    assert rows[-1][1]["fn"] == pytest.approx(kn(EMOD_C, RI, RJ) * delta, rel=1e-9)


def test_moments_balance_angular_momentum(tmp_path):
    """Free spheres, sliding and rolling: tau_1 + tau_2 + x_1 x F_1 + x_2 x F_2 = 0."""
    delta = 2e-5
    xj = RI + RJ - delta
    motion = "fix nve all nve/sphere\nvelocity s2 set -0.03 0.05 0.02\nvelocity s1 set 0 0 0"
    extra = "set atom 2 omega 0 30 10\nset atom 1 omega 5 0 -20"
    run_lmp(script(ri=RI, rj=RJ, xj=xj, motion=motion, nsteps=300, extra=extra, dt=1e-7),
            tmp_path)
    frames = read_atom_dump(tmp_path / "atoms.dump")
    checked = 0
    for step, f in frames:
        X = np.column_stack([f["x"], f["y"], f["z"]])
        F = np.column_stack([f["fx"], f["fy"], f["fz"]])
        T = np.column_stack([f["c_tq[1]"], f["c_tq[2]"], f["c_tq[3]"]])
        if np.abs(F).max() == 0:
            continue
        L = T.sum(axis=0) + np.cross(X, F).sum(axis=0)
        scale = np.abs(T).max() + np.abs(np.cross(X, F)).max()
        assert np.abs(L).max() <= 1e-9 * scale, step
        assert np.abs(F.sum(axis=0)).max() < 1e-12 * np.abs(F).max()
        checked += 1
    assert checked > 50


def test_pull_off_force_is_f0(tmp_path):
    """Fine contact pulled apart slowly: the largest tensile force is F0, reached as the
    linear force vanishes at zero gap; beyond D0 nothing is left."""
    delta, v, dt = 1e-5, 0.5, 1e-6
    nsteps = int((delta + 1.2 * D0) / (v * dt))
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move linear {v} 0 0"
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ - delta, motion=motion, nsteps=nsteps,
                   dt=dt, phase="fine", every=1)
    fx = np.array([c.get("fx", 0.0) for _, c in rows])     # +x = tensile on sphere 1
    gap = np.array([c.get("gap", np.nan) for _, c in rows])
    assert fx.max() == pytest.approx(F0, rel=2e-3)
    assert abs(gap[np.argmax(fx)]) < 2 * v * dt
    assert rows[-1][1].get("phase", 0.0) == 0.0
