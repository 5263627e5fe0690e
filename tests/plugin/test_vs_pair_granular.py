"""Coarse-only bidisperse packing: tropdem against LAMMPS' own pair granular.

pair granular with hooke (k_n per type pair from Eq. 2), linear_history (k_t = K_s = K_n,
mu 0.4), rolling sds (k_roll = K_s, mu_roll 0.7) and zero damping is the coarse law. Our
'kinematics granular' takes the relative velocity with full radii as pair granular does.

Remaining differences (measured ~1e-8 of the largest force after 200 steps, ~5e-6 after 1000):
round-off from a different order of operations and pair granular's threshold for rotating the
springs into the tangent plane (it skips the rotation when |h.n| k < 1e-10 F_crit), amplified
by the chaotic dynamics of a colliding packing (about x10 per 200 steps).

The packing is run without neighbour rebuilds: when pair granular passes a contact's history
to the partner atom it negates the rolling displacement, which is even under i<->j, so its
rolling torque flips sign (see test_history_transfer.py); tropdem does not, so the two would
part at the first rebuild that changes which atom stores a contact.
"""
import math

import numpy as np
import pytest

from tests.helpers.lmprun import read_atom_dump, run_lmp
from tests.helpers.packings import bidisperse_lattice

R = {1: 2e-3, 2: 3e-3}
EMOD, MU, MUR = 370e6, 0.4, 0.7


def kn(ti: int, tj: int) -> float:
    """Eq. 2: K_n = E_mod pi r^2 / (R_i + R_j), r = min(R_i, R_j)."""
    r = min(R[ti], R[tj])
    return EMOD * math.pi * r * r / (R[ti] + R[tj])


COMMON = """
units si
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
read_data packing.data
neighbor 2e-3 bin
neigh_modify every 1 delay 0 check yes
fix 1 all nve/sphere
timestep 1e-6
dump d all custom 100 {name}.dump id x y z fx fy fz tqx tqy tqz
dump_modify d format float %.17g sort id
run 1000
"""


def granular_coeffs() -> str:
    lines = ["pair_style granular"]
    for ti, tj in ((1, 1), (1, 2), (2, 2)):
        k = repr(kn(ti, tj))
        lines.append(f"pair_coeff {ti} {tj} hooke {k} 0 tangential linear_history {k} 0 {MU} "
                     f"rolling sds {k} 0 {MUR}")
    return "\n".join(lines)


def run(tmp_path, name, pair_lines):
    script = COMMON.replace("read_data packing.data", "read_data packing.data\n" + pair_lines)
    proc = run_lmp(script.format(name=name), tmp_path, name=f"in.{name}")
    assert "Neighbor list builds = 0" in proc.stdout, "the comparison must not rebuild lists"
    frames = read_atom_dump(tmp_path / f"{name}.dump")
    return {step: f for step, f in frames}


def vec(f, keys):
    return np.column_stack([f[k] for k in keys])


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("vsgran")
    bidisperse_lattice(tmp / "packing.data")
    coeff = f"pair_coeff * * coarse emod {EMOD} kratio 1 mu {MU} mur {MUR}"
    return {
        "granular": run(tmp, "granular", granular_coeffs()),
        "tropdem": run(tmp, "tropdem",
                       f"pair_style granular/tropdem phase coarse kinematics granular\n{coeff}"),
        "pfc": run(tmp, "pfc", f"pair_style granular/tropdem phase coarse\n{coeff}"),
    }


def rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def test_same_forces_at_step_zero(runs):
    g, t = runs["granular"][0], runs["tropdem"][0]
    F = ("fx", "fy", "fz")
    assert np.abs(vec(g, F)).max() > 1.0, "the packing must have contacts at step 0"
    assert rel(vec(t, F), vec(g, F)) < 1e-12
    # no history yet: both kinematics give the same normal forces
    assert rel(vec(runs["pfc"][0], F), vec(g, F)) < 1e-12


def test_same_trajectory_over_1000_steps(runs):
    g, t = runs["granular"], runs["tropdem"]
    X, F, T = ("x", "y", "z"), ("fx", "fy", "fz"), ("tqx", "tqy", "tqz")
    for step in range(100, 1001, 100):
        assert np.abs(vec(t[step], X) - vec(g[step], X)).max() < 1e-9, step    # m; R >= 2 mm
        assert rel(vec(t[step], F), vec(g[step], F)) < 1e-4, step
        assert rel(vec(t[step], T), vec(g[step], T)) < 1e-4, step
    # the packing really moved and rolled: torques are not negligible
    assert np.abs(vec(g[1000], T)).max() > 1e-4


def test_pfc_kinematics_differ_at_order_delta_over_r(runs):
    """Default levers R - delta/2 change the tangential increments by O(delta/R)."""
    g, p, t = runs["granular"][100], runs["pfc"][100], runs["tropdem"][100]
    T = ("tqx", "tqy", "tqz")
    d_pfc, d_gran = rel(vec(p, T), vec(g, T)), rel(vec(t, T), vec(g, T))
    assert d_pfc > 100 * d_gran
    assert d_pfc < 0.2
