"""The ball-wall contact of fix tropdem/cell and its output vector, on one sphere.

Expectations are worked by hand from the law chosen in docs/model.md §7 / doc/fix_tropdem_cell.md:
K_n = pi E_mod R, f_n = K_n delta (delta = R - distance of the centre from the wall plane);
wall friction: an incremental spring K_s = K_n / kratio driven by the sliding speed, capped at
mu f_n, torque (-d n) x f_s with lever d = R - delta; stresses = wall force / current wall area
(the product of the two other wall distances); e = V / V_s - 1 with V_s = 4/3 pi R^3.
"""
import math

import numpy as np
import pytest

from tests.helpers.cellsample import EMOD_WALL, PREAMBLE, VEC
from tests.helpers.lmprun import read_atom_dump, run_lmp, thermo_table

R = 4e-3
RHO = 2710.0
BOX = (-R - 1e-3, 0.02, -0.01, 0.012, -R - 2e-4, 0.015)   # xlo xhi ylo yhi zlo zhi


def one_ball(body: str, boundary: str = "f f f", extra_fix: str = "", procs: str = "") -> str:
    b = " ".join(repr(v) for v in BOX)
    return PREAMBLE.format(boundary=boundary) + f"""{procs}
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box
create_atoms 1 single 0 0 0
set atom 1 diameter {2 * R!r} density {RHO}
pair_style granular/tropdem phase coarse
pair_coeff * *
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
timestep 1e-6
fix cell all tropdem/cell box {b} {extra_fix}
{body}
"""


def vec_cols():
    return " ".join(f"f_cell[{k}]" for k in range(1, 29))


def test_normal_force_stress_and_output_vector(tmp_path):
    """Ball pushed into the xlo wall by delta after the set-up check: F = pi E R delta."""
    delta = 3e-5
    xball = BOX[0] + R - delta
    body = f"""fix hold all move linear 0 0 0
run 0
set atom 1 x {xball!r}
thermo_style custom step {vec_cols()}
thermo_modify format float %.17g
dump d all custom 1 atoms.dump id fx fy fz
dump_modify d format float %.17g
run 0
"""
    run_lmp(one_ball(body), tmp_path)
    t = {k: v[-1] for k, v in thermo_table(tmp_path / "log.lammps").items()}
    f = lambda name: t[f"f_cell[{VEC[name]}]"]
    F = math.pi * EMOD_WALL * R * delta
    Lx, Ly, Lz = BOX[1] - BOX[0], BOX[3] - BOX[2], BOX[5] - BOX[4]
    assert f("Fxlo") == pytest.approx(F, rel=1e-9)
    for w in ("Fxhi", "Fylo", "Fyhi", "Fzlo", "Fzhi"):
        assert f(w) == 0.0
    assert f("nc") == 1
    assert f("sxx") == pytest.approx(F / (2 * Ly * Lz), rel=1e-9)   # mean of the two x walls
    assert f("syy") == 0.0 and f("szz") == 0.0
    assert f("p") == pytest.approx(F / (2 * Ly * Lz) / 3, rel=1e-9)
    assert f("q") == pytest.approx(-F / (2 * Ly * Lz) / 2, rel=1e-9)
    V = Lx * Ly * Lz
    assert f("vol") == pytest.approx(V, rel=1e-12)
    assert f("e") == pytest.approx(V / (4 / 3 * math.pi * R ** 3) - 1, rel=1e-12)
    for k, name in enumerate(("xlo", "xhi", "ylo", "yhi", "zlo", "zhi")):
        assert f(name) == BOX[k]
    for name in ("ea", "ev", "ex", "ey", "dLx", "dLy", "dLz", "I"):
        assert f(name) == 0.0
    atoms = read_atom_dump(tmp_path / "atoms.dump")[-1][1]
    assert atoms["fx"][0] == pytest.approx(F, rel=1e-9)     # pushed into the cell (+x)
    assert atoms["fy"][0] == 0.0 and atoms["fz"][0] == 0.0


def sliding(tmp_path, nsteps, mu, kratio=1.0, v=0.05, delta=2e-5, every=1, procs="",
            body_extra="", x0=0.0, nprocs=1):
    """Ball pressed into the zlo wall by delta, sliding along +x at speed v (fix move)."""
    zball = BOX[4] + R - delta
    body = f"""run 0
set atom 1 x {x0!r} z {zball!r}
fix slide all move linear {v} 0 0
compute tq all property/atom tqx tqy tqz proc
dump d all custom {every} atoms.dump id x fx fy fz c_tq[1] c_tq[2] c_tq[3] c_tq[4]
dump_modify d format float %.17g
{body_extra}
run {nsteps}
"""
    run_lmp(one_ball(body, extra_fix=f"mu {mu} kratio {kratio}", procs=procs), tmp_path,
            nprocs=nprocs)
    return read_atom_dump(tmp_path / "atoms.dump")


def test_frictionless_by_default(tmp_path):
    frames = sliding(tmp_path, 200, mu=0.0)
    for _, a in frames:
        assert a["fx"][0] == 0.0 and a["fy"][0] == 0.0
        assert a["fz"][0] > 0.0


def test_wall_friction_spring_and_coulomb_cap(tmp_path):
    """f_s grows by K_s v dt per step, stops at mu f_n; torque = d f_s about y."""
    mu, v, dt, delta = 0.3, 0.05, 1e-6, 2e-5
    kn = math.pi * EMOD_WALL * R
    cap = mu * kn * delta
    nstick = cap / (kn * v * dt)
    frames = sliding(tmp_path, int(2 * nstick), mu=mu, v=v, delta=delta)
    for step, a in frames[1:]:
        expect = min(kn * v * dt * step, cap)
        # friction opposes the sliding (+x) of the contact point
        assert a["fx"][0] == pytest.approx(-expect, rel=1e-9, abs=1e-12 * cap)
        assert a["fz"][0] == pytest.approx(kn * delta, rel=1e-9)
        lever = R - delta
        assert a["c_tq[2]"][0] == pytest.approx(lever * expect, rel=1e-9, abs=1e-12 * cap)
    assert frames[-1][1]["fx"][0] == pytest.approx(-cap, rel=1e-12)


@pytest.mark.slow
def test_friction_history_follows_the_atom_to_another_rank(tmp_path):
    """Two ranks split along x; the ball slides across x = 0 while still sticking (soft shear
    spring, kratio 1000): the spring must keep growing linearly after the migration."""
    mu, v, dt, delta, kratio = 0.5, 1.0, 1e-6, 1e-5, 1000.0
    kn = math.pi * EMOD_WALL * R
    ks = kn / kratio
    cap = mu * kn * delta
    assert cap / (ks * v * dt) > 3000        # still sticking at the end of the run
    frames = sliding(tmp_path, 3000, mu=mu, kratio=kratio, v=v, delta=delta, every=50,
                     procs="processors 2 1 1", x0=-1e-3, nprocs=2)
    procs = {int(a["c_tq[4]"][0]) for _, a in frames}
    assert procs == {0, 1}, "the ball never changed rank"
    for step, a in frames[1:]:
        assert a["fx"][0] == pytest.approx(-ks * v * dt * step, rel=1e-9)


@pytest.mark.slow
def test_friction_history_in_restart_file(tmp_path):
    """Write a restart while the spring is loaded (sticking), read it back: it continues."""
    mu, v, dt, delta, kratio = 0.5, 1.0, 1e-6, 1e-5, 1000.0
    kn = math.pi * EMOD_WALL * R
    ks = kn / kratio
    first = one_ball(f"""run 0
set atom 1 x 0.0 z {BOX[4] + R - delta!r}
fix slide all move linear {v} 0 0
run 1000
write_restart mid.restart
""", extra_fix=f"mu {mu} kratio {kratio}")
    run_lmp(first, tmp_path, name="in.first")
    second = PREAMBLE.format(boundary="f f f") + f"""read_restart mid.restart
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
timestep 1e-6
fix cell all tropdem/cell
fix slide all move linear {v} 0 0
dump d all custom 100 atoms.dump id x fx fy fz
dump_modify d format float %.17g
run 1000
"""
    run_lmp(second, tmp_path, name="in.second")
    frames = read_atom_dump(tmp_path / "atoms.dump")
    assert frames[0][0] == 1000 and frames[-1][0] == 2000
    for step, a in frames:
        assert a["fx"][0] == pytest.approx(-ks * v * dt * step, rel=1e-9)
