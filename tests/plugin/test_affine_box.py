"""Contacts in a deforming periodic box see the affine part of the relative motion.

`fix deform ... remap x` maps every atom with the box (scaled coordinates kept) and leaves the
velocities alone; the shear spring of the contact law must still grow by K_s times the
tangential relative displacement (doc/pair_granular_tropdem.md, "Deforming periodic box").
The atoms here are not integrated (no fix nve), so their only motion is the remap: the
expected spring is K_s times the tangential part of the change of the branch vector, read from
the dumped positions (pure geometry; the pair style computes the increment from the box rate).

Two pairs: one inside the box, one across the periodic x boundary (an image pair). With
`remap x` both move affinely; with `remap v` the atoms are not remapped, only the image of the
boundary pair moves with the box length (LAMMPS shifts the ghost velocity by the box rate), so
the interior spring must stay zero and the boundary one follow the image shift.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from tests.helpers.lmprun import read_local_dump, run_lmp, thermo_table

R = 5e-3                 # m, all radii
DELTA = 1e-5             # m, initial overlap
EMOD = 370e6
KN = EMOD * math.pi * R * R / (2 * R)       # Eq. 2, equal spheres
KS = KN                                     # kratio 1
L = 0.1                  # m, box side
NSTEPS = 10
DT = 1e-6


def _script(deform: str, pair_extra: str = "", triclinic: bool = False) -> str:
    b = (2 * R - DELTA) / math.sqrt(2.0)    # branch (1, 0, 1) b: normal at 45 degrees
    # pair 1 inside; pair 2 across x = +-L/2 (atom 4 is the image of x3 + b minus L)
    x1 = (-0.01, -0.025, -0.01)
    x3 = (L / 2 - 0.002, 0.025, 0.0)
    x4 = (x3[0] + b - L, x3[1], x3[2] + b)
    atoms = [x1, (x1[0] + b, x1[1], x1[2] + b), x3, x4]
    region = (f"region box prism {-L/2} {L/2} {-L/2} {L/2} {-L/2} {L/2} 0 0 0" if triclinic
              else f"region box block {-L/2} {L/2} {-L/2} {L/2} {-L/2} {L/2}")
    creates = "\n".join(f"create_atoms 1 single {x!r} {y!r} {z!r}" for x, y, z in atoms)
    p = " ".join(f"p{k}" for k in range(1, 21))
    return f"""units si
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary p p p
processors * 1 1
{region}
create_box 1 box
{creates}
set group all diameter {2 * R!r} density 2650
pair_style granular/tropdem phase coarse {pair_extra}
pair_coeff * * coarse mu 0.4 mur 0
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
compute ids all property/local patom1 patom2
compute pl all pair/local {p}
dump dl all local 1 pair.dump c_ids[1] c_ids[2] c_pl[*]
dump_modify dl format float %.17g
timestep {DT}
{deform}
thermo 1
thermo_style custom step lx ly lz yz xz xy
thermo_modify format float %.17g
run {NSTEPS}
"""


def _frames(tmp_path):
    """{step: {(id1, id2): (tangential force on atom 1 (3), branch x1 - x2 (3))}}"""
    out = {}
    for step, cols in read_local_dump(tmp_path / "pair.dump"):
        rows = {}
        for k in range(len(cols["c_ids[1]"])):
            key = (int(cols["c_ids[1]"][k]), int(cols["c_ids[2]"][k]))
            ft = np.array([cols[f"c_pl[{m}]"][k] for m in (5, 6, 7)])
            br = np.array([cols[f"c_pl[{m}]"][k] for m in (18, 19, 20)])
            rows[key] = (ft, br)
        out[step] = rows
    return out


def _box(tmp_path):
    """Shape matrix H (upper triangular, LAMMPS convention) at every step, from the thermo."""
    t = thermo_table(tmp_path / "log.lammps")
    out = {}
    for k, step in enumerate(t["Step"].astype(int)):
        out[step] = np.array([[t["Lx"][k], t["Xy"][k], t["Xz"][k]],
                              [0.0, t["Ly"][k], t["Yz"][k]],
                              [0.0, 0.0, t["Lz"][k]]])
    return out


def _expected(frames, box, key, step, image_shift=False):
    """K_s times the tangential relative displacement of atom 2 with respect to atom 1 from the
    start to the positions the spring has seen at `step`: those after the box change of the
    step before (fix deform changes the box at the end of a step; the next force evaluation
    sees it). remap x: the branch vector is mapped with the box, b = H(n-1) H(0)^-1 b(0);
    remap v (image_shift): the atoms keep their positions and only the image of atom 4 moves
    with the box length; the spring integrates the ghost velocity, which LAMMPS shifts by the
    box rate from the first step on, so it runs one box change ahead of the image:
    b = b(0) -+ (Lx(n) - Lx(0)) e_x."""
    ft, _ = frames[step][key]
    b0 = frames[0][key][1]
    if image_shift:
        b_seen = b0.copy()
        if 4 in key and 3 in key:
            sign = -1.0 if key[0] == 3 else 1.0     # b = x_1 - x_2, atom 4's image at x4 + Lx
            b_seen[0] += sign * (box[step][0, 0] - box[0][0, 0])
    else:
        b_seen = box[step - 1] @ np.linalg.solve(box[0], b0)
    n = -b_seen / np.linalg.norm(b_seen)            # from atom 1 to atom 2
    du = -(b_seen - b0)                             # relative displacement of 2 w.r.t. 1
    du_t = du - np.dot(du, n) * n
    return ft, KS * du_t                            # tangential force on atom 1


CASES = {
    # deform command, pair keywords, triclinic, (interior moves?, boundary moves?)
    "remap x, z compressed": ("fix d all deform 1 z erate -10 remap x", "", False),
    "remap x, x stretched and z compressed": ("fix d all deform 1 x erate 5 z erate -10 remap x", "", False),
    "remap x, volume": ("fix d all deform 1 z erate -10 x volume y volume remap x", "", False),
    "remap x, simple shear xz": ("fix d all deform 1 xz erate 10 remap x", "", True),
}


@pytest.mark.parametrize("case", list(CASES))
def test_remap_x_springs_follow_affine_motion(tmp_path, case):
    deform, extra, tri = CASES[case]
    run_lmp(_script(deform, extra, tri), tmp_path)
    frames, box = _frames(tmp_path), _box(tmp_path)
    moved = 0
    for key in frames[NSTEPS]:
        ft, want = _expected(frames, box, key, NSTEPS)
        assert np.linalg.norm(want) > 0.01, (case, key, want)     # the motion is not trivial
        np.testing.assert_allclose(ft, want, rtol=0, atol=2e-3 * np.linalg.norm(want),
                                   err_msg=f"{case}: pair {key}")
        moved += 1
    assert moved == 2


def test_affine_no_reproduces_the_blind_spot(tmp_path):
    """`affine no`: the velocity-only kinematics of LAMMPS' pair granular — no spring at all
    although both pairs are sheared (the failure the affine term corrects)."""
    run_lmp(_script("fix d all deform 1 z erate -10 remap x", "affine no"), tmp_path)
    frames, box = _frames(tmp_path), _box(tmp_path)
    for key, (ft, _) in frames[NSTEPS].items():
        _, want = _expected(frames, box, key, NSTEPS)
        assert np.linalg.norm(want) > 0.01
        assert np.linalg.norm(ft) == 0.0


def test_remap_v_only_image_pairs_move(tmp_path):
    """`remap v`: atoms keep their positions, the image of the boundary pair moves with the
    box length. The spring of each pair follows its own geometry: zero inside, the image
    shift across the boundary (carried by the ghost velocities, no affine term added)."""
    run_lmp(_script("fix d all deform 1 x erate 1 remap v"), tmp_path)
    frames, box = _frames(tmp_path), _box(tmp_path)
    by_kind = {}
    for key in frames[NSTEPS]:
        ft, want = _expected(frames, box, key, NSTEPS, image_shift=True)
        kind = "boundary" if 3 in key else "interior"
        by_kind[kind] = (ft, want)
        np.testing.assert_allclose(ft, want, rtol=0, atol=2e-3 * max(np.linalg.norm(want), 1.0),
                                   err_msg=f"remap v: pair {key}")
    assert np.linalg.norm(by_kind["interior"][1]) == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(by_kind["boundary"][1]) > 0.01


def _springs(path):
    """{pair: tangential force on atom 1} of the last frame of a pair dump"""
    step, cols = read_local_dump(path)[-1]
    return step, {(int(a), int(b)): np.array([cols[f"c_pl[{m}]"][k] for m in (5, 6, 7)])
                  for k, (a, b) in enumerate(zip(cols["c_ids[1]"], cols["c_ids[2]"]))}


def test_affine_increments_continue_across_runs_and_restarts(tmp_path):
    """The box change at the end of the last step of a run reaches the springs at the next
    step of the following run, also after write_restart / read_restart (the pair keeps the box
    of its last increment in the restart file): 20 steps in one run, in two runs, and in two
    processes give the same springs (a lost increment would be 1/20 of them)."""
    deform = "fix d all deform 1 z vel -0.5 x vel 0.25 remap x"
    one = _script(deform).replace(f"run {NSTEPS}", f"run {2 * NSTEPS}")
    run_lmp(one, tmp_path / "one")
    two = _script(deform).replace(f"run {NSTEPS}", f"run {NSTEPS}\nrun {NSTEPS}")
    run_lmp(two, tmp_path / "two")
    first = _script(deform) + "write_restart half.restart\n"
    run_lmp(first, tmp_path / "rst")
    p = " ".join(f"p{k}" for k in range(1, 21))
    second = f"""units si
atom_style sphere
read_restart half.restart
comm_modify vel yes
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
compute ids all property/local patom1 patom2
compute pl all pair/local {p}
dump dl all local {NSTEPS} pair2.dump c_ids[1] c_ids[2] c_pl[*]
dump_modify dl format float %.17g
{deform}
run {NSTEPS}
"""
    run_lmp(second, tmp_path / "rst", name="in.second")
    s1, ref = _springs(tmp_path / "one" / "pair.dump")
    s2, two_runs = _springs(tmp_path / "two" / "pair.dump")
    s3, restarted = _springs(tmp_path / "rst" / "pair2.dump")
    assert s1 == s2 == s3 == 2 * NSTEPS
    for key, f in ref.items():
        assert np.linalg.norm(f) > 0.1
        np.testing.assert_allclose(two_runs[key], f, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(restarted[key], f, rtol=1e-9, atol=1e-12)


def test_bad_affine_value_is_named(tmp_path):
    from tests.helpers.lmprun import error_line
    proc = run_lmp(_script("", "affine maybe"), tmp_path, check=False)
    assert proc.returncode != 0
    assert "'affine maybe' is not one of auto, yes, no" in error_line(proc)


@pytest.mark.slow
def test_affine_springs_do_not_depend_on_ranks(tmp_path):
    """The box rate is global and the term depends on the pair's branch vector only: 1 and 2
    MPI ranks give the same springs (`processors * 1 1`: on 2 ranks the boundary pair has its
    atoms on the two ranks)."""
    deform = "fix d all deform 1 z erate -10 x erate 5 remap x"
    run_lmp(_script(deform), tmp_path / "one")
    run_lmp(_script(deform), tmp_path / "two", nprocs=2)
    s1, one = _springs(tmp_path / "one" / "pair.dump")
    s2, two = _springs(tmp_path / "two" / "pair.dump")
    assert s1 == s2 == NSTEPS

    def canon(springs):     # the pair's order in the dump may differ: spring on the lower id
        return {tuple(sorted(k)): (f if k[0] < k[1] else -f) for k, f in springs.items()}
    one, two = canon(one), canon(two)
    assert set(one) == set(two) and len(one) == 2
    for key in one:
        assert np.linalg.norm(one[key]) > 0.1
        np.testing.assert_allclose(two[key], one[key], rtol=1e-12, atol=1e-14)
