"""Post-processor against LAMMPS on a real packing produced by the plugin.

A periodic polydisperse packing, compacted with fix deform, mixture of coarse (registered) and
fine contacts with the attraction range active. Compared, on one frame:
- compute contact/local rows = compute pair/local (cutoff type) rows with p1 != 0;
- Love-Weber stress of tropdem_post = `compute pressure NULL virial` (periodic box, the pair
  virial is the whole virial), to 1e-8 relative;
- touching contacts per particle = `compute contact/atom`;
- rattlers (0 or 1 touching contact) = `compute rattlers/atom radius 2 1`: with ntries 1 LAMMPS
  makes a single pass, which is the paper's rule; more passes would also remove particles
  left with < 2 contacts by the removal of others (a cascade the paper's rule does not do).
"""
import numpy as np
import pytest

from tests.helpers.layouts import CONTACT_DUMP_COLUMNS
from tests.helpers.lmprun import read_atom_dump, read_local_dump, run_lmp, thermo_table
from tests.helpers.packings import random_polydisperse

import tropdem_post as tp

COLS = " ".join(CONTACT_DUMP_COLUMNS)

SCRIPT = f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
read_data packing.data
pair_style granular/tropdem phase registry
pair_coeff * *
neighbor 1e-3 multi
comm_modify mode multi vel yes
contact_registry read registry.txt
fix 1 all nve/sphere
fix d all damping/cundall 0.7 0.7
fix 2 all deform 1 x scale 0.9 y scale 0.9 z scale 0.9 remap x
timestep 2e-6
run 3000
unfix 2
compute cl all contact/local
compute pl all pair/local dist {' '.join(f'p{k}' for k in range(1, 21))}
compute pp all property/local patom1 patom2
compute ca all contact/atom
compute ra all rattlers/atom radius 2 1
compute pv all pressure NULL virial
dump c all local 1 contacts.dump c_cl[*]
dump_modify c {' '.join(f'colname {k+1} {n}' for k, n in enumerate(COLS.split()))} format float %.17g
dump p all local 1 pairs.dump c_pp[1] c_pp[2] c_pl[*]
dump_modify p format float %.17g
dump a all custom 1 atoms.dump id radius x y z c_ca c_ra
dump_modify a format float %.17g
thermo_style custom step vol c_pv[1] c_pv[2] c_pv[3] c_pv[4] c_pv[5] c_pv[6]
thermo_modify format float %.17g
run 0
"""


@pytest.fixture(scope="module")
def packing_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("real")
    random_polydisperse(tmp / "packing.data", n=300, rmin=2e-3, rmax=5e-3, solid_fraction=0.4,
                        vscale=0.05, seed=11)
    rng = np.random.default_rng(2)
    pairs = sorted({tuple(sorted(map(int, rng.integers(1, 301, 2)))) for _ in range(900)})
    (tmp / "registry.txt").write_text("".join(f"{a} {b}\n" for a, b in pairs if a != b))
    run_lmp(SCRIPT, tmp)
    return tmp


def test_contact_local_equals_pair_local_interacting_rows(packing_run):
    (_, cl), = read_local_dump(packing_run / "contacts.dump")
    (_, pl), = read_local_dump(packing_run / "pairs.dump")
    keep = pl["c_pl[2]"] != 0                        # p1: phase
    assert keep.sum() == len(cl["id1"]) > 50
    key_pl = {tuple(sorted((int(a), int(b)))): k for k, (a, b) in
              enumerate(zip(pl["c_pp[1]"][keep], pl["c_pp[2]"][keep]))}
    names = COLS.split()[2:]
    for r in range(len(cl["id1"])):
        a, b = int(cl["id1"][r]), int(cl["id2"][r])
        k = key_pl[tuple(sorted((a, b)))]
        sign = 1.0 if (a, b) == (int(pl["c_pp[1]"][keep][k]), int(pl["c_pp[2]"][keep][k])) else -1.0
        for m, n in enumerate(names):
            v_pl = pl[f"c_pl[{m + 2}]"][keep][k]
            odd = n in ("ftx", "fty", "ftz", "mrx", "mry", "mrz", "fx", "fy", "fz", "dx", "dy", "dz")
            assert cl[n][r] == pytest.approx((sign if odd else 1.0) * v_pl, rel=1e-9, abs=1e-15), n


def test_love_weber_stress_equals_compute_pressure(packing_run):
    frame = next(iter(tp.read_contacts(packing_run / "contacts.dump")))
    assert {1, 2} <= set(np.unique(frame.phase).astype(int)), "both phases present"
    assert np.any(frame.gap > 0), "attraction-only contacts present"
    th = thermo_table(packing_run / "log.lammps")
    vol = th["Volume"][-1]
    sigma = tp.stress_from_contacts(frame, vol)
    p = [th[f"c_pv[{k}]"][-1] for k in range(1, 7)]
    # LAMMPS tallies xy = sum d_x f_y, xz = sum d_x f_z, yz = sum d_y f_z (f on atom 1), i.e.
    # sigma[1,0], sigma[2,0], sigma[2,1] of sigma_ij = sum f_i d_j / V; the tensor is not
    # symmetric (rolling couples), so the other triangle differs
    ours = np.array([sigma[0, 0], sigma[1, 1], sigma[2, 2], sigma[1, 0], sigma[2, 0], sigma[2, 1]])
    assert np.abs(ours - np.array(p)).max() <= 1e-8 * max(abs(v) for v in p)
    assert p[0] + p[1] + p[2] > 0 and abs(sigma[0, 1] - sigma[1, 0]) > 1e-6 * abs(p[0])


def test_coordination_and_rattlers_match_lammps(packing_run):
    frame = next(iter(tp.read_contacts(packing_run / "contacts.dump")))
    (_, atoms), = read_atom_dump(packing_run / "atoms.dump")
    ids = atoms["id"].astype(np.int64)
    counts = tp.touching_counts(ids, frame)
    assert np.array_equal(counts, atoms["c_ca"].astype(int))
    assert counts.max() >= 4
    ratt = tp.rattlers(ids, frame)
    assert np.array_equal(ratt, atoms["c_ra"] > 0)
    assert 0 < ratt.sum() < len(ids)
