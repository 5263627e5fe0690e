"""Strain, fixed and constant-volume modes of fix tropdem/cell (undrained, oedometer paths).

Every expectation is geometry worked by hand from the wall positions the fix reports:
V = (xhi - xlo)(yhi - ylo)(zhi - zlo); engineering strains eps = (L0 - L)/L0 from the lengths
of the first output row (after 'fix_modify cell reference'); a prescribed axial history
eps_a(t) = A sin(2 pi t / T) or eps_a = R t; equal lateral strains L/L0 = sqrt(L0_z / L_z) at
constant volume; void ratio e = V / V_s - 1 with V_s from the radii of the data file; inertial
number I = eps_dot d50 sqrt(rho / p) with d50 the mass-weighted median diameter.
"""
import math

import numpy as np
import pytest

from tests.helpers.cellsample import (DT, SOLID_DENSITY, cell, compacted_sample, restart_script, sample_radii,
                        thermo_line)
from tests.helpers.lmprun import run_lmp, thermo_table

WALLS = ["xlo", "xhi", "ylo", "yhi", "zlo", "zhi"]


@pytest.fixture(scope="module")
def sample(tmp_path_factory):
    return compacted_sample(tmp_path_factory)


def run_path(tmp_path, sample, modify, nsteps, keys, every=100, extra=""):
    body = f"""{extra}
fix_modify cell reference {modify}
{thermo_line(keys, every=every)}
run {nsteps}
"""
    run_lmp(restart_script(sample, body), tmp_path)
    log = tmp_path / "log.lammps"
    t = thermo_table(log)
    return {k: cell(log, k) for k in keys}, t["Step"]


def lengths(c):
    return [c["xhi"] - c["xlo"], c["yhi"] - c["ylo"], c["zhi"] - c["zlo"]]


def test_constant_volume_over_cyclic_undrained_run(tmp_path, sample):
    """3 sinusoidal cycles of 0.2 % axial strain amplitude at constant volume (30000 steps)."""
    amp, period = 2e-3, 0.01
    c, steps = run_path(
        tmp_path, sample, "xy volume z strain v_cyc", 30000,
        WALLS + ["vol", "ea", "ev", "ex", "ey", "szz", "p"],
        extra=f"variable t0 equal $(time)\nvariable cyc equal {amp}*sin(2*PI*(time-v_t0)/{period})")
    L = lengths(c)
    V = L[0] * L[1] * L[2]
    V0 = V[0]
    assert np.abs(V / V0 - 1).max() <= 1e-9
    assert np.abs(c["vol"] / V - 1).max() <= 1e-12
    assert np.abs(c["ev"]).max() <= 1e-9
    # the prescribed axial history
    t = (steps - steps[0]) * DT
    expect = amp * np.sin(2 * np.pi * t / period)
    assert np.allclose((L[2][0] - L[2]) / L[2][0], expect, rtol=0, atol=1e-12)
    assert np.allclose(c["ea"], expect, rtol=0, atol=1e-12)
    # equal lateral strains: L_x / L_x0 = L_y / L_y0 = sqrt(L_z0 / L_z)
    stretch = np.sqrt(L[2][0] / L[2])
    assert np.allclose(L[0] / L[0][0], stretch, rtol=1e-12)
    assert np.allclose(L[1] / L[1][0], stretch, rtol=1e-12)
    assert np.allclose(c["ex"], c["ey"], rtol=0, atol=1e-14)
    # the walls load the sample (the test is not vacuous): sigma_zz rises in the first
    # compression, and this loose sample loses most of its mean stress over the cycles
    assert c["szz"].max() > 1.05 * c["szz"][0]
    assert c["p"][-1] < 0.5 * c["p"][0]


def test_oedometer_lateral_strain_exactly_zero(tmp_path, sample):
    """xy fixed, z compressed at 1 /s for 5000 steps: lateral walls never move."""
    rate, nsteps = 1.0, 5000
    c, steps = run_path(tmp_path, sample, f"xy fixed z strain rate {rate}", nsteps,
                        WALLS + ["ex", "ey", "ea", "sxx", "syy", "szz"])
    for w in ("xlo", "xhi", "ylo", "yhi"):
        assert np.all(c[w] == c[w][0]), w
    assert np.all(c["ex"] == 0.0) and np.all(c["ey"] == 0.0)
    t = (steps - steps[0]) * DT
    assert np.allclose(c["ea"], rate * t, rtol=1e-9, atol=1e-15)
    # 1-D compression: the axial stress rises, the lateral walls take a part of it (0 < K0 < 1)
    assert c["szz"][-1] > 1.5 * c["szz"][0]
    k0 = 0.5 * (c["sxx"][-1] + c["syy"][-1]) / c["szz"][-1]
    assert 0.0 < k0 < 1.0


def test_strain_rate_void_ratio_and_inertial_number(tmp_path_factory, tmp_path, sample):
    """Drained triaxial start: z at a constant engineering rate, sigma_3 servo on x and y."""
    rate = 0.5
    c, steps = run_path(tmp_path, sample, f"xy stress 100e3 z strain rate {rate}", 4000,
                        WALLS + ["ea", "vol", "e", "p", "I", "dLx", "dLy", "dLz"])
    L = lengths(c)
    t = (steps - steps[0]) * DT
    assert np.allclose(c["ea"], rate * t, rtol=1e-9, atol=1e-15)
    assert np.allclose(L[2], L[2][0] * (1 - rate * t), rtol=1e-12)
    # z walls symmetric about their midpoint
    mid = 0.5 * (c["zlo"] + c["zhi"])
    assert np.allclose(mid, mid[0], rtol=0, atol=1e-15)
    radii = sample_radii(tmp_path_factory)
    vs = np.sum(4.0 / 3.0 * np.pi * radii ** 3)
    V = L[0] * L[1] * L[2]
    assert np.allclose(c["e"], V / vs - 1, rtol=1e-12)
    # d50 by mass: smallest diameter with at least half the solid volume below or at it
    r = np.sort(radii)
    cum = np.cumsum(r ** 3) / np.sum(r ** 3)
    d50 = 2 * r[np.searchsorted(cum, 0.5)]
    # axial rate of the last step: R L0 / L (engineering rate over the current length)
    assert np.allclose(np.abs(c["dLz"][1:]) / L[2][1:], rate * L[2][0] / L[2][1:], rtol=1e-6)
    # I from the largest rate of the three axes of the last step
    edot = np.max([np.abs(c[f"dL{a}"][1:]) / L[k][1:] for k, a in enumerate("xyz")], axis=0)
    expect_I = edot * d50 * np.sqrt(SOLID_DENSITY / c["p"][1:])
    assert np.allclose(c["I"][1:], expect_I, rtol=1e-6)
