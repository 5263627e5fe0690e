"""Ghost communication of a polydisperse packing on 2 ranks: `comm_modify mode multi` and
`reduce/multi`.

With `mode multi` LAMMPS sends each size collection (here: atom type) as far as its largest
interaction with any collection reaches, so small spheres travel a shorter distance than with
`mode single` (fewer ghosts) while every sphere still sees all its partners: the forces must
be those of `mode single` to round-off. `reduce/multi` cuts the small spheres' distance to
their interactions among equal or smaller spheres, which is too short for the newton-off list
of granular/tropdem (the rank owning a large sphere misses small ghosts touching it): the pair
style must refuse it with an ERROR naming the setting.
"""
import numpy as np

from tests.helpers.lmprun import error_line, read_atom_dump, run_lmp

SCRIPT = """
units si
atom_style sphere
atom_modify map array
boundary p p p
tropdem_packing packing.data n 800 grading loguniform dmin 2e-3 ratio 10 overlaps 250 &
  fraction 0.4 seed 11 types 4
read_data packing.data
velocity all create 1e-3 5 dist gaussian
pair_style granular/tropdem phase registry
pair_coeff * *
neighbor 1e-3 multi
neigh_modify every 1 delay 0 check yes
comm_modify mode ${mode} vel yes ${extra}
fix 1 all nve/sphere
timestep 1e-6
run 100
dump d all custom 1 final.dump id fx fy fz tqx tqy tqz
dump_modify d format float %.17g sort id
run 0
"""


def run(tmp_path, name, nprocs, mode, extra="", check=True):
    return run_lmp(SCRIPT, tmp_path / name, nprocs=nprocs, check=check,
                   variables={"mode": mode, "extra": extra})


def final(tmp_path, name):
    f = read_atom_dump(tmp_path / name / "final.dump")[-1][1]
    return (np.column_stack([f["fx"], f["fy"], f["fz"]]),
            np.column_stack([f["tqx"], f["tqy"], f["tqz"]]))


def ghosts(proc) -> float:
    """Largest ghost count of a rank at the end of the last run (LAMMPS' 'Nghost' line)."""
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("Nghost:")]
    return float(lines[-1].split()[3])


def test_mode_multi_gives_the_forces_of_mode_single(tmp_path):
    single = run(tmp_path, "single", 2, "single")
    multi = run(tmp_path, "multi", 2, "multi")
    run(tmp_path, "one", 1, "multi")
    # the test must exercise per-collection cut-offs: multi sends fewer ghosts than single
    assert ghosts(multi) < 0.9 * ghosts(single), (ghosts(multi), ghosts(single))
    fs, ts = final(tmp_path, "single")
    fm, tm = final(tmp_path, "multi")
    f1, t1 = final(tmp_path, "one")
    assert np.count_nonzero(np.abs(fs).sum(axis=1)) > 200, "too few spheres in contact"
    # 100 steps of other summation orders: round-off only (1e-8 of the largest force)
    for f, t in ((fm, tm), (f1, t1)):
        assert np.abs(f - fs).max() < 1e-8 * np.abs(fs).max()
        assert np.abs(t - ts).max() < 1e-8 * np.abs(ts).max()


def test_reduce_multi_is_refused(tmp_path):
    proc = run(tmp_path, "reduce", 2, "multi", "reduce/multi", check=False)
    assert proc.returncode != 0
    line = error_line(proc)
    assert "granular/tropdem" in line and "comm_modify reduce/multi" in line, line
    assert "final.dump" not in [p.name for p in (tmp_path / "reduce").iterdir()]
