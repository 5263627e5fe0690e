"""The decks' time step: energy checks at dt = dtfactor r_min sqrt(8 rho/(3 E_max))
with the decks' default dtfactor (decks/common/defaults.in), undamped.

Expectations, derived independently of the code:

* velocity Verlet (fix nve/sphere) on a linear system conserves the shadow energy
  H~ = E - (dt^2/8) (sum |F|^2/m + sum |T|^2/I) exactly (E kinetic + elastic energy), so the
  measured E fluctuates while H~ stays put, as long as every mode has omega dt < 2;
* a head-on collision of two equal spheres (reduced mass m/2, spring K_n, theta = omega dt,
  omega^2 = 2 K_n / m): the leapfrog invariant u^2 + omega^2 x_n x_(n+1) of the relative motion
  gives, for a contact entered at overlap s dt v_in and left at overlap s' dt v_out,
  v_out^2 / v_in^2 = (1 - theta^2 s (1 - s)) / (1 - theta^2 s' (1 - s')), so within
  [1 - theta^2/4, 1/(1 - theta^2/4)] (restitution 1 in continuous time).
"""
import math
import re
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.layouts import CONTACT_DUMP_COLUMNS
from tests.helpers.lmprun import read_atom_dump, read_local_dump, run_lmp, thermo_table
from tests.helpers.packings import bidisperse_lattice
from tests.helpers import twospheres
from tests.helpers.twospheres import EMOD_C, RHO, kn

ROOT = Path(__file__).resolve().parents[2]
DEFAULTS = ROOT / "decks" / "common" / "defaults.in"
COLS = list(CONTACT_DUMP_COLUMNS)


def deck_dtfactor() -> float:
    m = re.search(r"^variable\s+dtfactor\s+index\s+(\S+)", DEFAULTS.read_text(), re.M)
    assert m, f"{DEFAULTS}: no 'variable dtfactor index' line"
    return float(m.group(1))


def tau(rmin: float, emax: float = EMOD_C) -> float:
    """sqrt(m/K_n) of two spheres of radius rmin: rmin sqrt(8 rho / (3 E)) (system.in)."""
    return rmin * math.sqrt(8.0 * RHO / (3.0 * emax))


PAIR = ("pair_style granular/tropdem phase coarse\n"
        "pair_coeff * * coarse emod 370e6 kratio 1 mu 0.4 mur 0.7 "
        "fine emod 30e6 kratio 1 mu 0.4 mur 0.37 f0 1.5 d0 0.5e-3\n")


def collide(tmp_path: Path, factor: float, s: float, r: float = 2e-3, v: float = 0.05):
    """Two spheres of radius r approach head-on at +-v; the contact starts at the 6th step with
    overlap s * dt * 2v. Returns dt and, per step, the gap and the approach speed."""
    dt = factor * tau(r)
    g0 = (6 - s) * 2 * v * dt          # gap after n steps: g0 - n 2 v dt
    motion = (f"velocity s1 set {v!r} 0 0\nvelocity s2 set {-v!r} 0 0\nfix nve all nve/sphere")
    extra = "dump v all custom 1 vel.dump id x vx\ndump_modify v format float %.17g sort id"
    nsteps = int(math.ceil(2 * 6 + math.pi / math.sqrt(2) / factor)) + 10
    run_lmp(twospheres.script(r, r, 2 * r + g0, motion, nsteps, dt=dt, extra=extra), tmp_path)
    frames = read_atom_dump(tmp_path / "vel.dump")
    gap = np.array([f["x"][1] - f["x"][0] - 2 * r for _, f in frames])
    vrel = np.array([f["vx"][0] - f["vx"][1] for _, f in frames])    # approach speed
    return dt, gap, vrel


@pytest.mark.parametrize("s", [0.1, 0.3, 0.5, 0.7, 0.9])
def test_two_sphere_collision_energy(tmp_path, s):
    f = deck_dtfactor()
    r = 2e-3
    m = RHO * 4.0 / 3.0 * math.pi * r ** 3
    theta = math.sqrt(2.0 * kn(EMOD_C, r, r) / m) * f * tau(r)
    assert theta == pytest.approx(math.sqrt(2.0) * f, rel=1e-12)
    assert theta < 2.0, "the pair's normal mode is unstable at the decks' step"
    dt, gap, vrel = collide(tmp_path, f, s)
    touch = np.flatnonzero(gap < 0)
    assert touch.size >= 2 and np.all(np.diff(touch) == 1), "one contact, several steps"
    first, last = touch[0], touch[-1]
    v_in, v_out = vrel[0], -vrel[-1]
    assert vrel[0] == pytest.approx(0.1, rel=1e-12) and v_out > 0
    s_in = -gap[first] / (dt * v_in)
    s_out = -gap[last] / (dt * v_out)
    assert s_in == pytest.approx(s, rel=1e-6)
    ratio = v_out ** 2 / v_in ** 2
    expect = (1 - theta ** 2 * s_in * (1 - s_in)) / (1 - theta ** 2 * s_out * (1 - s_out))
    assert ratio == pytest.approx(expect, rel=1e-9)
    assert 1 - theta ** 2 / 4 <= ratio <= 1 / (1 - theta ** 2 / 4)
    # contact duration: pi / omega in continuous time, within two steps
    assert (last - first + 1) * dt == pytest.approx(math.pi / (theta / dt), abs=2 * dt)


def lattice_run(tmp_path: Path, factor: float, nsteps: int = 20000, every: int = 100):
    """Undamped bidisperse cubic lattice (64 spheres, r = 2 and 3 mm, every neighbour
    compressed by 0.05 % of the spacing, small random velocities and spins), periodic box.
    Returns per frame: E (kinetic + elastic, J), the shadow term (dt^2/8) G, KE0, slides."""
    rmin = 2e-3
    dt = factor * tau(rmin)
    bidisperse_lattice(tmp_path / "lat.data", n1d=4, r_small=rmin, r_big=3e-3,
                       gap_factor=0.9995, jitter=0.0, vscale=0.01, wscale=5.0)
    names = " ".join(f"colname {k + 1} {n}" for k, n in enumerate(COLS))
    script = f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
read_data lat.data
{PAIR}
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
timestep {dt!r}
fix nve all nve/sphere
compute ke all ke
compute er all erotate/sphere
compute cl all contact/local
compute nslide all reduce sum c_cl[15] c_cl[16] inputs local
compute tq all property/atom tqx tqy tqz
dump c all local {every} contacts.dump c_cl[*]
dump_modify c format float %.17g {names}
dump a all custom {every} atoms.dump id radius fx fy fz c_tq[1] c_tq[2] c_tq[3]
dump_modify a format float %.17g sort id
thermo {every}
thermo_style custom step c_ke c_er c_nslide[1] c_nslide[2]
thermo_modify norm no
run {nsteps}
"""
    run_lmp(script, tmp_path)
    th = thermo_table(tmp_path / "log.lammps")
    atoms = read_atom_dump(tmp_path / "atoms.dump")
    radius = dict(zip(atoms[0][1]["id"].astype(int), atoms[0][1]["radius"]))
    elastic = []
    for _, c in read_local_dump(tmp_path / "contacts.dump"):
        k = (c["phase"] > 0) & (c["gap"] < 0)
        delta, fn, ft, mr = -c["gap"][k], c["fn"][k], c["ft"][k], c["mr"][k]
        r1 = np.array([radius[int(i)] for i in c["id1"][k]])
        r2 = np.array([radius[int(i)] for i in c["id2"][k]])
        rm = r1 * r2 / (r1 + r2)
        # K_n = f_n / delta, K_s = K_n (kratio 1), K_r = K_s R_m^2 (Eqs. 2, 5, 6)
        kn_ = fn / delta
        elastic.append(np.sum(0.5 * fn * delta + ft ** 2 / (2 * kn_) + mr ** 2 / (2 * kn_ * rm ** 2)))
    shadow = []
    for _, a in atoms:
        mass = RHO * 4.0 / 3.0 * np.pi * a["radius"] ** 3
        inertia = 0.4 * mass * a["radius"] ** 2
        g = np.sum((a["fx"] ** 2 + a["fy"] ** 2 + a["fz"] ** 2) / mass
                   + (a["c_tq[1]"] ** 2 + a["c_tq[2]"] ** 2 + a["c_tq[3]"] ** 2) / inertia)
        shadow.append(dt ** 2 / 8.0 * g)
    kin = th["c_ke"] + th["c_er"]
    energy = kin + np.array(elastic)
    slides = th["c_nslide[1]"].max() + th["c_nslide[2]"].max()
    return energy, np.array(shadow), kin[0], slides


def test_packing_energy_at_deck_step(tmp_path):
    """At the decks' step the undamped packing keeps its shadow energy to 1e-3 of its
    vibration energy over 20 000 steps (no contact slides, so nothing dissipates)."""
    f = deck_dtfactor()
    energy, shadow, ke0, slides = lattice_run(tmp_path, f)
    assert slides == 0
    h = energy - shadow
    assert np.max(np.abs(h - h[0])) < 1e-3 * ke0
    # the measured energy itself moves by the shadow term only (O((omega dt)^2) of KE0)
    assert np.max(np.abs(energy - energy[0])) < 0.5 * ke0


def test_packing_energy_check_fails_above_the_limit(tmp_path):
    """The same check at dtfactor 0.7 (past this lattice's stability limit, between 0.5 and
    0.6 measured, bench/RESULTS.md, "Time step"): the energy is not kept."""
    energy, shadow, ke0, slides = lattice_run(tmp_path, 0.7, nsteps=5000)
    h = energy - shadow
    assert np.max(np.abs(h - h[0])) > 1.0 * ke0
