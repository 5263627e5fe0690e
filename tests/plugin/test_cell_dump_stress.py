"""Stress, volume and rattlers from the dumps of a wall-cell run (fix tropdem/cell).

The particle dump carries each particle's ball-wall contacts (the fix's per-atom array, named
as pnames in decks/common/cell_walls.in names them), so the post-processor's Love-Weber stress
covers the whole cell, V sigma = sum_pairs f (x) d + sum_wall-contacts f (x) (x - x_c), with V
the volume between the wall planes (thermo). Independent expectations:

* the wall columns against the ball-wall law from positions and radii only (K_n = pi E R,
  f = K_n (R - d) along the wall normal, lever d: tests/helpers/cellsample.wall_virial);
* the identity, exact for any state (divergence theorem over the cell, frictionless walls):
      sigma_LW,bb = sigma_wall,bb + (1/V) sum_p F_p,b (x_p,b - mid_b)
  with F_p the pair + wall force on particle p (dumped with damping switched off) and mid_b
  the midpoint of the b walls — at static equilibrium (F_p = 0) the dump stress equals the
  wall stresses; here it is checked to round-off in a sheared state;
* rattlers (0 or 1 contact of any type, ball-wall contacts included) as compute contact/phases
  counts them;
* compute contact/phases' partial stresses (pc qc pf qf pw qw) are the post-processor's of the
  same frame (contacts of each phase, the wall term, over the volume between the walls), and
  add up to its stress of the whole cell.
"""
from __future__ import annotations

import numpy as np
import pytest

from tests.helpers.cellsample import VEC, compacted_sample, restart_script, wall_virial
from tests.helpers.lmprun import run_lmp, thermo_table

import tropdem_post as tp
from tropdem_post.tables import frame_row

WALL_COLS = ["wfx", "wfy", "wfz"] + [f"wv{a}{b}" for a in "xyz" for b in "xyz"] + ["nwall"]


def _body(shear_steps: int) -> str:
    names = " ".join(f"colname {13 + k} {c}" for k, c in enumerate(WALL_COLS))
    cols = " ".join(f"f_cell[{k}]" for k in range(1, 29))
    phase_stress = " ".join(f"c_ph[{k}]" for k in range(18, 24))    # pc qc pf qf pw qw
    shear = (f"fix_modify cell reference xy stress 100e3 z strain rate 2.0\nrun {shear_steps}\n"
             if shear_steps else "")
    return f"""{shear}unfix damp
compute cl all contact/local
compute ph all contact/phases
dump p all custom 1 particles.dump id type radius x y z vx vy vz fx fy fz f_cell[*]
dump_modify p format float %.17g {names}
dump c all local 1 contacts.dump c_cl[*]
dump_modify c format float %.17g colname 1 id1 colname 2 id2 colname 3 phase colname 4 gap &
  colname 5 fn colname 17 fx colname 18 fy colname 19 fz colname 20 dx colname 21 dy colname 22 dz
thermo_style custom step c_ph[6] c_ph[7] {phase_stress} {cols}
thermo_modify format float %.17g
run 0
"""


@pytest.fixture(scope="module", params=[0, 3000], ids=["held", "sheared"])
def frame(request, tmp_path_factory):
    d = tmp_path_factory.mktemp(f"dump_stress_{request.param}")
    run_lmp(restart_script(compacted_sample(tmp_path_factory), _body(request.param)), d)
    t = {k: v[-1] for k, v in thermo_table(d / "log.lammps").items()}
    parts = next(iter(tp.read_particles(d / "particles.dump")))
    contacts = next(iter(tp.read_contacts(d / "contacts.dump")))
    return t, parts, contacts


def _cell(t, key):
    return t[f"f_cell[{VEC[key]}]"]


def test_wall_columns_are_the_ball_wall_law(frame):
    t, parts, _ = frame
    lo = [_cell(t, w) for w in ("xlo", "ylo", "zlo")]
    hi = [_cell(t, w) for w in ("xhi", "yhi", "zhi")]
    atoms = {"x": parts.x[:, 0], "y": parts.x[:, 1], "z": parts.x[:, 2], "radius": parts.radius}
    want = wall_virial(atoms, lo, hi)
    got = tp.stress.wall_virial(parts.extra)
    np.testing.assert_allclose(np.diag(got), want, rtol=1e-9)
    assert np.all(want > 0)
    # frictionless walls: the wall force is normal, so the virial is diagonal
    assert np.abs(got - np.diag(np.diag(got))).max() == 0.0
    n_touch = sum(((parts.x[:, k] - lo[k]) < parts.radius).sum()
                  + ((hi[k] - parts.x[:, k]) < parts.radius).sum() for k in range(3))
    assert parts.extra["nwall"].sum() == n_touch == _cell(t, "nc")


def test_dump_love_weber_stress_is_the_wall_stress(frame):
    t, parts, contacts = frame
    V = _cell(t, "vol")
    row = frame_row(parts, contacts, V)
    lo = np.array([_cell(t, w) for w in ("xlo", "ylo", "zlo")])
    hi = np.array([_cell(t, w) for w in ("xhi", "yhi", "zhi")])
    F = np.column_stack([parts.extra[c] for c in ("fx", "fy", "fz")])
    residual = np.sum(F * (parts.x - 0.5 * (lo + hi)), axis=0) / V
    p_wall = _cell(t, "p")
    for k, name in enumerate(("sxx", "syy", "szz")):
        wall = _cell(t, name)
        assert row[f"lw_{name}"] == pytest.approx(wall + residual[k], rel=1e-9, abs=1e-9 * p_wall)
    # close to equilibrium the residual is small: the dump stress is the wall stress
    assert np.abs(residual).max() < 0.02 * p_wall
    # the boundary term matters: without it the dump stress is far off
    pair_only = tp.stress_from_contacts(contacts, V)
    assert abs(pair_only[2, 2] / _cell(t, "szz") - 1) > 0.05


def test_rattlers_count_wall_contacts_as_the_compute_does(frame):
    t, parts, contacts = frame
    row = frame_row(parts, contacts, _cell(t, "vol"))
    assert row["n_particles"] == t["c_ph[6]"]
    assert row["n_rattlers"] == t["c_ph[7]"]
    without_walls = int(tp.rattlers(parts.ids, contacts).sum())
    assert without_walls > row["n_rattlers"], "some particle is held by a wall and one particle"


def test_compute_partial_stresses_are_the_dump_ones(frame):
    t, parts, contacts = frame
    V = _cell(t, "vol")
    row = frame_row(parts, contacts, V)
    got = dict(zip(("pc", "qc", "pf", "qf", "pw", "qw"), (t[f"c_ph[{k}]"] for k in range(18, 24))))
    p_wall = _cell(t, "p")
    for key, col in (("pc", "lw_p_coarse"), ("qc", "lw_q_axi_coarse"), ("pf", "lw_p_fine"),
                     ("qf", "lw_q_axi_fine"), ("pw", "lw_p_walls"), ("qw", "lw_q_axi_walls")):
        assert got[key] == pytest.approx(row[col], rel=1e-9, abs=1e-9 * p_wall), key
    # the sample is all coarse (phase coarse); the walls' term is the boundary's share
    assert got["pf"] == 0.0 and got["pw"] > 0.05 * p_wall
    assert got["pc"] + got["pf"] + got["pw"] == pytest.approx(row["lw_p"], rel=1e-9)
    assert got["qc"] + got["qf"] + got["qw"] == pytest.approx(row["lw_q_axi"], rel=1e-9,
                                                              abs=1e-9 * p_wall)
