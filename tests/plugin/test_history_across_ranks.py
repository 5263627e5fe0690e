"""Contact memory through neighbour rebuilds, sorting, migration and restarts.

A streaming (10 m/s, Galilean-invariant) polydisperse packing under isotropic compaction
crosses the periodic box and the rank boundaries many times while contacts form, slide and
roll; half of the pairs that meet are registered (coarse), the others are fine with the
attraction range active. The same run on 1, 2 and 4 ranks, newton on and off, must give the
same contact forces and phase counts: only round-off differs between decompositions
(summation order), measured at ~1e-13 relative here, so forces are compared to 1e-8 of the
largest force and the integer counts exactly.
"""
import numpy as np
import pytest

from tests.helpers.lmprun import read_atom_dump, run_lmp, thermo_table
from tests.helpers.packings import random_polydisperse

pytestmark = pytest.mark.slow

SETUP = """
newton ${newton}
units si
atom_style sphere
atom_modify map array sort 50 2e-2
boundary p p p
"""

PAIR = """
pair_style granular/tropdem phase registry
pair_coeff * *
neighbor 1e-3 multi
neigh_modify every 1 delay 0 check yes
comm_modify mode multi vel yes
fix 1 all nve/sphere
compute ph all contact/phases
thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] press c_ph[18] c_ph[19] c_ph[20] c_ph[21] c_ph[22] c_ph[23] c_ph[24] c_ph[25] c_ph[26] c_ph[27]
thermo_modify format float %.15g
thermo 100
timestep 2e-6
"""

FINAL = """
dump d all custom 1 final.dump id x y z fx fy fz tqx tqy tqz
dump_modify d format float %.17g sort id
run 0
"""

SCRIPT = (SETUP + "read_data packing.data\nvelocity all set 10.0 3.0 0.0 sum yes\n" + PAIR
          + "contact_registry read registry.txt\n"
          + "fix 2 all deform 1 x scale 0.8 y scale 0.8 z scale 0.8 remap x\n"
          + "run 500\nunfix 2\nrun 100\n" + FINAL)


def make_inputs(path):
    random_polydisperse(path / "packing.data", n=400, rmin=2e-3, rmax=5e-3,
                        solid_fraction=0.45, vscale=0.05, seed=3)
    rng = np.random.default_rng(5)
    pairs = set()
    while len(pairs) < 600:
        a, b = sorted(rng.integers(1, 401, 2))
        if a != b:
            pairs.add((int(a), int(b)))
    lines = ["# registry for the rank test"] + [f"{a} {b}" for a, b in sorted(pairs)]
    (path / "registry.txt").write_text("\n".join(lines) + "\n")


def final_state(path):
    f = read_atom_dump(path / "final.dump")[-1][1]
    return {k: np.column_stack([f[a] for a in k]) for k in (("fx", "fy", "fz"), ("tqx", "tqy", "tqz"),
                                                             ("x", "y", "z"))}


@pytest.fixture(scope="module")
def rank_runs(tmp_path_factory):
    base = tmp_path_factory.mktemp("ranks")
    make_inputs(base)
    out = {}
    for nprocs, newton in ((1, "on"), (2, "on"), (2, "off"), (4, "on")):
        d = base / f"np{nprocs}_{newton}"
        d.mkdir()
        for f in ("packing.data", "registry.txt"):
            (d / f).write_bytes((base / f).read_bytes())
        proc = run_lmp(SCRIPT, d, nprocs=nprocs, variables={"newton": newton})
        builds = [int(ln.split("=")[1]) for ln in proc.stdout.splitlines()
                  if ln.startswith("Neighbor list builds")]
        out[(nprocs, newton)] = (final_state(d), thermo_table(d / "log.lammps"), sum(builds))
    return out


def test_many_rebuilds_happened(rank_runs):
    _, _, builds = rank_runs[(1, "on")]
    assert builds >= 20


def test_same_forces_and_counts_on_1_2_4_ranks(rank_runs):
    ref, ref_thermo, _ = rank_runs[(1, "on")]
    F, T = ("fx", "fy", "fz"), ("tqx", "tqy", "tqz")
    assert ref_thermo["c_ph[1]"][-1] > 0 and ref_thermo["c_ph[2]"][-1] > 0, \
        "both phases must be present"
    assert ref_thermo["c_ph[3]"].max() > 0, "attraction-only contacts must occur"
    for key, (state, thermo, _) in rank_runs.items():
        fmax = np.abs(ref[F]).max()
        assert np.abs(state[F] - ref[F]).max() < 1e-8 * fmax, key
        assert np.abs(state[T] - ref[T]).max() < 1e-8 * np.abs(ref[T]).max(), key
        for c in ("c_ph[1]", "c_ph[2]", "c_ph[3]", "c_ph[4]"):
            assert np.array_equal(thermo[c], ref_thermo[c]), (key, c)
        # the phases' partial stresses (pc qc pf qf pw qw) and shares (spc sqc spf sqf)
        pmax = np.abs(ref_thermo["c_ph[18]"]).max() + np.abs(ref_thermo["c_ph[20]"]).max()
        for k in range(18, 24):
            c = f"c_ph[{k}]"
            assert np.abs(thermo[c] - ref_thermo[c]).max() <= 1e-8 * pmax, (key, c)
        for k in (24, 26):     # the shares of p (those of q: a ratio of small q's early on)
            c = f"c_ph[{k}]"
            assert np.abs(thermo[c] - ref_thermo[c]).max() <= 1e-8, (key, c)
    assert ref_thermo["c_ph[18]"][-1] > 0 and ref_thermo["c_ph[20]"][-1] != 0


RESTART_A = (SETUP + "read_data packing.data\nvelocity all set 10.0 3.0 0.0 sum yes\n" + PAIR
             + "contact_registry read registry.txt\n"
             + "fix 2 all deform 1 x scale 0.8 y scale 0.8 z scale 0.8 remap x\n"
             + "run 400\nunfix 2\nrestart 150 mid.*.restart\nrun 300\n" + FINAL)
RESTART_B = (SETUP.replace("atom_style sphere\n", "") + "read_restart mid.600.restart\n"
             + PAIR.replace("pair_style granular/tropdem phase registry\npair_coeff * *\n", "")
             + "run 100\n" + FINAL)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_continues_the_same_run(tmp_path, nprocs):
    """A restart file written during a run (step 600 of 700) continues exactly like the
    uninterrupted run: history, phases and registry come back from the file."""
    make_inputs(tmp_path)
    run_lmp(RESTART_A, tmp_path, nprocs=nprocs, variables={"newton": "on"}, name="in.a")
    full = final_state(tmp_path)
    thermo_a = thermo_table(tmp_path / "log.lammps")
    proc = run_lmp(RESTART_B, tmp_path, nprocs=nprocs, variables={"newton": "on"}, name="in.b")
    assert "granular/tropdem" in proc.stdout
    cont = final_state(tmp_path)
    thermo_b = thermo_table(tmp_path / "log.lammps")
    F, T = ("fx", "fy", "fz"), ("tqx", "tqy", "tqz")
    assert np.abs(cont[F] - full[F]).max() < 1e-9 * np.abs(full[F]).max()
    assert np.abs(cont[T] - full[T]).max() < 1e-9 * np.abs(full[T]).max()
    for c in ("c_ph[1]", "c_ph[2]", "c_ph[4]"):
        assert thermo_b[c][-1] == thermo_a[c][-1], c
