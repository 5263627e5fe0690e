"""The coarse law through tropdem (``phase coarse``) and through LIGGGHTS 3.8, an independent
DEM code (``pair gran model hooke/stiffness tangential history rolling_friction epsd2`` with
the same stiffnesses; see tests/helpers/liggghts.py for the mapping and the known differences).

Two spheres with prescribed motions (fix move, the same in both engines): the whole history
of forces and torques, step by step, through the Coulomb and the rolling caps. A dense
bidisperse packing sheared slowly with normal damping: the stress-strain curves.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from tests.helpers.liggghts import ATOM_COLUMNS, ATOM_FORMAT, coarse_pair, needs_liggghts, run_liggghts
from tests.helpers.lmprun import read_atom_dump, run_lmp
from tests.helpers.twospheres import EMOD_C, MU_C, MUR_C, RHO, kn, rm, script

pytestmark = needs_liggghts

RI, RJ = 5e-3, 2e-3
DELTA = 2e-5
K = kn(EMOD_C, RI, RJ)


def liggghts_two(xj: float, motion: str, nsteps: int, dt: float, every: int,
                 mu: float = MU_C, mur: float = MUR_C) -> str:
    return f"""
units si
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05 units box
create_box 1 box
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
{coarse_pair({(1, 1): K}, 1, mu, mur)}
create_atoms 1 single 0 0 0 units box
create_atoms 1 single {xj!r} 0 0 units box
set atom 1 diameter {2 * RI!r} density {RHO}
set atom 2 diameter {2 * RJ!r} density {RHO}
group s1 id 1
group s2 id 2
{motion}
timestep {dt!r}
dump da all custom {every} atoms.dump {ATOM_COLUMNS}
dump_modify da sort id format "{ATOM_FORMAT}"
run {nsteps}
"""


def both(tmp_path, motion: str, nsteps: int, dt: float, every: int):
    """Atom dumps (per step: forces and torques of both spheres) from both engines."""
    xj = RI + RJ - DELTA
    coeff = f"coarse emod {EMOD_C} kratio 1 mu {MU_C} mur {MUR_C}"
    run_lmp(script(ri=RI, rj=RJ, xj=xj, motion=motion, nsteps=nsteps, coeff=coeff, dt=dt,
                   every=every), tmp_path / "tropdem")
    run_liggghts(liggghts_two(xj, motion, nsteps, dt, every), tmp_path / "liggghts")
    t = read_atom_dump(tmp_path / "tropdem" / "atoms.dump")
    g = read_atom_dump(tmp_path / "liggghts" / "atoms.dump")
    assert [s for s, _ in t] == [s for s, _ in g]
    ft = np.array([np.column_stack([f[k] for k in ("fx", "fy", "fz")]) for _, f in t])
    fg = np.array([np.column_stack([f[k] for k in ("fx", "fy", "fz")]) for _, f in g])
    tt = np.array([np.column_stack([f[k] for k in ("c_tq[1]", "c_tq[2]", "c_tq[3]")])
                   for _, f in t])
    tg = np.array([np.column_stack([f[k] for k in ("tqx", "tqy", "tqz")]) for _, f in g])
    x = np.array([np.column_stack([f[k] for k in ("x", "y", "z")]) for _, f in t])
    return ft, fg, tt, tg, x


def split(f1: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Normal (along 1 -> 2) and tangential magnitude of the force on sphere 1, per frame."""
    n = x[:, 1] - x[:, 0]
    n /= np.linalg.norm(n, axis=1)[:, None]
    fnorm = np.einsum("ij,ij->i", f1, n)
    return fnorm, np.linalg.norm(f1 - fnorm[:, None] * n, axis=1)


def test_slide_history_and_coulomb_cap(tmp_path):
    """Sphere 2 slides past sphere 1 along y: the shear spring loads at K_s v dt per step
    and saturates at mu f_n; forces and torques of both spheres agree at every step."""
    v, dt, nsteps = 0.01, 1e-6, 1500
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move linear 0 {v} 0"
    ft, fg, tt, tg, x = both(tmp_path, motion, nsteps, dt, every=10)
    fnorm, fs = split(ft[:, 0], x)
    gap = np.linalg.norm(x[:, 1] - x[:, 0], axis=1) - RI - RJ
    np.testing.assert_allclose(-fnorm, -K * gap, rtol=1e-9)      # repulsion K_n delta
    # elastic branch: K_s v dt per step; then the Coulomb cap mu f_n, held while sliding
    assert fs[5] == pytest.approx(K * v * dt * 50, rel=1e-3)
    assert fs[60] == pytest.approx(K * v * dt * 600, rel=1e-3)
    assert fs[60] < MU_C * -fnorm[60]
    np.testing.assert_allclose(fs[-50:], MU_C * -fnorm[-50:], rtol=1e-9)
    # measured 1.6e-10 / 4e-10: LIGGGHTS projects the shear displacement as the normal tilts
    # (length shrinks ~theta^2/2 per step), tropdem rotates it
    scale_f, scale_t = np.abs(ft).max(), np.abs(tt).max()
    np.testing.assert_allclose(fg, ft, rtol=0, atol=1e-9 * scale_f)
    np.testing.assert_allclose(tg, tt, rtol=0, atol=1e-9 * scale_t)


def test_roll_history_and_both_caps(tmp_path):
    """Sphere 2 spins in place about z: the contact point slides (shear force to mu f_n) and
    the rolling spring K_s R_m^2 loads to mu_r f_n R_m; all steps agree."""
    period, dt, nsteps = 0.3, 1e-6, 1000
    xj = RI + RJ - DELTA
    motion = f"fix m1 s1 move linear 0 0 0\nfix m2 s2 move rotate {xj!r} 0 0 0 0 1 {period}"
    ft, fg, tt, tg, _ = both(tmp_path, motion, nsteps, dt, every=10)
    fn = K * DELTA
    w = 2 * math.pi / period
    # rolling moment on sphere 1 = torque minus the shear force's torque (lever R_i - delta/2)
    ftan = ft[:, 0, 1]
    mr = tt[:, 0, 2] - (RI - DELTA / 2) * ftan
    kr = K * rm(RI, RJ) ** 2
    assert abs(mr[5]) == pytest.approx(kr * w * dt * 50, rel=2e-3)    # elastic, step 50
    assert np.abs(mr).max() == pytest.approx(MUR_C * fn * rm(RI, RJ), rel=2e-3)
    assert np.abs(ftan).max() == pytest.approx(MU_C * fn, rel=2e-3)
    scale_f, scale_t = np.abs(ft).max(), np.abs(tt).max()
    np.testing.assert_allclose(fg, ft, rtol=0, atol=1e-12 * scale_f)   # round-off: 2e-15
    np.testing.assert_allclose(tg, tt, rtol=0, atol=1e-12 * scale_t)


def test_setup_force_call_applies_an_unstored_rolling_increment(tmp_path):
    """Why packings part from step 0: the spheres touch and spin relative to each other at
    the start of a run. tropdem (like LAMMPS' pair granular) applies only stored history in
    the setup force call: zero torque. LIGGGHTS' epsd2 adds k_r (omega_i - omega_j)_t dt
    there (not stored), so its step-0 torque is that increment, and step 1 starts again
    from an empty history plus one increment."""
    xj = RI + RJ - DELTA
    wi, wj = np.array([10.0, 20.0, 0.0]), np.array([0.0, 0.0, 30.0])
    data = f"""two spheres

2 atoms
1 atom types

-0.05 0.05 xlo xhi
-0.05 0.05 ylo yhi
-0.05 0.05 zlo zhi

Atoms

1 1 {2 * RI!r} {RHO} 0 0 0
2 1 {2 * RJ!r} {RHO} {xj!r} 0 0

Velocities

1 0 0 0 {wi[0]} {wi[1]} {wi[2]}
2 0 0 0 {wj[0]} {wj[1]} {wj[2]}
"""
    dt = 1e-6
    for sub in ("tropdem", "liggghts"):
        (tmp_path / sub).mkdir()
        (tmp_path / sub / "two.data").write_text(data)
    coeff = f"coarse emod {EMOD_C} kratio 1 mu {MU_C} mur {MUR_C}"
    trop = script(ri=RI, rj=RJ, xj=xj, motion="fix nve all nve/sphere", nsteps=0,
                  coeff=coeff, dt=dt)
    head, tail = trop.split("group s1 id 1")
    head = head[:head.index("region box")] + "read_data two.data\n"
    run_lmp(head + "group s1 id 1" + tail, tmp_path / "tropdem")
    lig = liggghts_two(xj, "fix nve all nve/sphere", 0, dt, 1)
    head, tail = lig.split("group s1 id 1")
    head = head[:head.index("region box")] + "read_data two.data\n" + \
        head[head.index("neighbor"):head.index("create_atoms")]
    run_liggghts(head + "group s1 id 1" + tail, tmp_path / "liggghts")
    t = read_atom_dump(tmp_path / "tropdem" / "atoms.dump")[0][1]
    g = read_atom_dump(tmp_path / "liggghts" / "atoms.dump")[0][1]
    assert np.abs([t[f"c_tq[{k}]"] for k in (1, 2, 3)]).max() == 0.0
    w = wi - wj
    w_t = w - w[0] * np.array([1.0, 0.0, 0.0])          # normal along x
    expect = -K * rm(RI, RJ) ** 2 * w_t * dt              # on sphere 1
    got = np.array([g[k][0] for k in ("tqx", "tqy", "tqz")])
    np.testing.assert_allclose(got, expect, rtol=1e-9, atol=1e-20)


# --- a dense packing sheared slowly -------------------------------------------------------
SIZES = (2e-3, 3e-3)          # radii of types 1 and 2
N_PACK, PHI0, PHI = 250, 0.30, 0.65
BETAN = 0.3                   # normal dashpot, fraction of critical
RATE, NSTEP, DT_PACK = 1.0, 40000, 1e-6     # 1/s: 4 % axial strain, inertial number ~3e-4
STRESS_TOL = 5e-3             # stated tolerance: 0.5 % of the largest q (and of p)


def pair_k(ti: int, tj: int) -> float:
    return kn(EMOD_C, SIZES[ti - 1], SIZES[tj - 1])


def m_eff(ti: int, tj: int) -> float:
    m = [RHO * 4.0 / 3.0 * math.pi * r ** 3 for r in SIZES]
    return m[ti - 1] * m[tj - 1] / (m[ti - 1] + m[tj - 1])


SHEAR = """
compute p all pressure thermo_temp virial
variable ez equal (lz-{lz0!r})/{lz0!r}
thermo 1000
thermo_style custom step v_ez c_p[1] c_p[2] c_p[3]
thermo_modify format float %.12g
fix 1 all nve/sphere
timestep {dt!r}
fix d all deform 1 z erate -{rate!r} x volume remap x
run {nsteps}
"""


def thermo_rows(text: str) -> np.ndarray:
    """step, e_z, sxx, syy, szz of the thermo block of a log (LIGGGHTS heads the columns
    Step ez p[1] ..., LAMMPS Step v_ez c_p[1] ...)."""
    rows, on = [], False
    for ln in text.splitlines():
        w = ln.split()
        if w[:2] in (["Step", "v_ez"], ["Step", "ez"]):
            on = True
            continue
        if on:
            try:
                rows.append([float(x) for x in w])
            except ValueError:
                on = False
    return np.array(rows)


@pytest.fixture(scope="module")
def sheared(tmp_path_factory):
    """Both engines shear the same dense packing (prepared by tropdem, frictionless, then
    at rest) at constant volume: z shortened at RATE, x stretched, y fixed."""
    from tests.helpers.packings import random_polydisperse
    tmp = tmp_path_factory.mktemp("ligshear")
    random_polydisperse(tmp / "loose.data", n=N_PACK, solid_fraction=PHI0, vscale=0.0, seed=3,
                        sizes=SIZES)
    box0 = float((tmp / "loose.data").read_text().split("xlo")[0].split()[-1])
    box = box0 * (PHI0 / PHI) ** (1.0 / 3.0)
    prep = f"""
units si
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
read_data loose.data
pair_style granular/tropdem phase coarse
pair_coeff * * coarse emod {EMOD_C} kratio 1 mu 0 mur 0 betan {BETAN}
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
fix 1 all nve/sphere
timestep {DT_PACK!r}
fix d all deform 1 x final 0 {box!r} y final 0 {box!r} z final 0 {box!r} remap x
run 40000
unfix d
run 20000
velocity all set 0 0 0
set group all omega 0 0 0
write_data dense.data
"""
    run_lmp(prep, tmp, name="in.prep")
    shear = SHEAR.format(lz0=box, dt=DT_PACK, rate=RATE, nsteps=NSTEP)
    trop = run_lmp(f"""
units si
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
read_data dense.data
# affine no: LIGGGHTS' pair gran (like LAMMPS' pair granular) builds its springs from the
# particles' velocities only, blind to the affine motion that 'fix deform ... remap x' imposes
# by moving positions; tropdem's default (affine auto) adds it, so the law is compared here
# under the same kinematics (pair_styles/doc/pair_granular_tropdem.md, "deforming box")
pair_style granular/tropdem phase coarse affine no
pair_coeff * * coarse emod {EMOD_C} kratio 1 mu {MU_C} mur {MUR_C} betan {BETAN}
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
""" + shear, tmp, name="in.tropdem")
    types = [(1, 1), (1, 2), (2, 2)]
    gamman = {p: 2 * BETAN * math.sqrt(pair_k(*p) / m_eff(*p)) for p in types}
    lig = run_liggghts(f"""
units si
atom_style granular
atom_modify map array
boundary p p p
newton off
communicate single vel yes
read_data dense.data
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
{coarse_pair({p: pair_k(*p) for p in types}, 2, MU_C, MUR_C, gamman)}
""" + shear, tmp, name="in.liggghts")
    return thermo_rows(trop.stdout), thermo_rows(lig.stdout)


def test_sheared_packing_stress_strain(sheared):
    """q = s_zz - s_xx and p' = (s_xx + s_yy + s_zz)/3 against e_z, every 0.1 % of strain:
    within STRESS_TOL of the largest q (and of p) all the way. (Measured: 8e-4 of q on
    2026-12-15; in a trial on a packing like it, halving mu_r in LIGGGHTS alone moved q by
    2 %, mu 0.4 -> 0.3 by 15 %.)"""
    t, g = sheared
    assert t.shape == g.shape and t.shape[0] == NSTEP // 1000 + 1
    np.testing.assert_allclose(g[:, 1], t[:, 1], atol=1e-12)
    q_t, q_g = t[:, 4] - t[:, 2], g[:, 4] - g[:, 2]
    p_t, p_g = t[:, 2:5].mean(axis=1), g[:, 2:5].mean(axis=1)
    # a real shear response: q grows by more than the initial p, and so does p (a dense
    # packing sheared at constant volume); the small packing starts slightly anisotropic
    assert q_t[-1] - q_t[0] > p_t[0] and p_t[-1] > 2 * p_t[0]
    np.testing.assert_allclose(q_g, q_t, rtol=0, atol=STRESS_TOL * np.abs(q_t).max())
    np.testing.assert_allclose(p_g, p_t, rtol=STRESS_TOL)
