"""Walls and periodic cell on the same prepared sample (bench/cells_compare.py, bench/CELLS.md).

The comparison runs at the quick size (N = 400), where the wall effect is still large. Its
tolerances are set for this size; the trend with N is in bench/CELLS.md. Measured 2026-12-15 to
eps_a = 3 %: max |d eps_v| = 0.0030, max |dq| = 0.35 p0. The volumetric responses must agree
closely. The wall cell's void ratio is higher, by the gap against its flat walls, and its
deviator is lower: the wall-prepared sample is not uniform. The sub-volume measure (interior())
is checked first on a lattice, against sums worked out by hand."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.append(str(Path(__file__).resolve().parents[2] / "bench"))
import cells_compare  # noqa: E402

from tropdem_post.contacts import contacts_from_arrays  # noqa: E402
from tropdem_post.particles import particles_from_arrays  # noqa: E402


def simple_cubic(n: int, r: float, force: tuple[float, float, float]):
    """n³ touching spheres of radius r on a simple cubic lattice (spacing 2r), each contact
    along axis a pressed by force[a] (N)."""
    idx = np.array([(i, j, k) for i in range(n) for j in range(n) for k in range(n)])
    ids = np.arange(1, n ** 3 + 1)
    number = {tuple(v): i for v, i in zip(idx, ids)}
    id1, id2, f, d = [], [], [], []
    for v, i in zip(idx, ids):
        for a in range(3):
            w = v.copy()
            w[a] += 1
            if w[a] < n:
                e = np.eye(3)[a]
                # force on 1 and branch x1 - x2, 1 the lower sphere: repulsion pushes it down
                id1.append(i), id2.append(number[tuple(w)])
                f.append(-force[a] * e), d.append(-2 * r * e)
    parts = particles_from_arrays(ids, np.full(ids.size, r), 2 * r * idx.astype(float))
    cons = contacts_from_arrays(np.array(id1), np.array(id2), 2, 0.0, 0.0, np.array(f), np.array(d))
    return parts, cons


def test_interior_void_ratio_and_stress_of_a_lattice():
    """Independent expectations on a simple cubic array: between the outer centre planes (margin
    r) the solid fraction is π/6 exactly; with the faces r/2 inside those planes the sub-volume
    holds (n-2)³ centres, the contacts along x weigh (n-2)³ in all, so σ_xx = F_x 2r (n-2)³ /
    ((2n-3) r)³ (→ F_x / (2r)², force over a cell face, as n grows)."""
    n, r, force = 7, 1e-3, (3.0, 2.0, 5.0)
    parts, cons = simple_cubic(n, r, force)
    # a voxel size incommensurate with the lattice, so that the spheres sample the grid alike
    e = cells_compare.interior(parts, cons, r, h=r / 17.3)["e"]
    assert e == pytest.approx(6 / np.pi - 1, rel=5e-3)
    s = cells_compare.interior(parts, cons, 1.5 * r, h=r / 8)
    assert s["size"] == pytest.approx(np.full(3, (2 * n - 3) * r))
    sigma = [fa * 2 * r * (n - 2) ** 3 / ((2 * n - 3) * r) ** 3 for fa in force]
    assert s["p"] == pytest.approx(sum(sigma) / 3, rel=1e-12)
    assert s["q"] == pytest.approx(sigma[2] - 0.5 * (sigma[0] + sigma[1]), rel=1e-12)


@pytest.mark.slow
def test_walls_and_periodic_on_the_same_sample(tmp_path):
    runs = tmp_path / "runs"
    runs.mkdir()
    # jobs=2: the two cells' tests side by side (independent processes: the same curves)
    r = cells_compare.compare(runs, "quick", jobs=2)
    assert len(r["grid"]) >= 10
    assert r["dev"].max() < 0.004
    assert r["dq_over_p0"].max() < 0.5
    e_walls, e_periodic = r["e0"]
    assert 0.05 < e_walls - e_periodic < 0.3
    # the wall cell's e includes the gap against its flat walls; without it (0.5 d50 from every
    # wall) the wall sample has the periodic copy's density and p0 (measured 0.807 vs 0.848,
    # 106 kPa): the two cells start from the same bulk state
    bulk, core = r["bulk"], r["core"]
    assert abs(bulk["e"] - e_periodic) < 0.06
    assert abs(bulk["p"] - r["p0"]) < 0.15 * r["p0"]
    # ... but not a uniform one: the wall-prepared sample has a dense shell and a looser, less
    # stressed core (2 d50 from the walls; measured e 1.077, p 50 kPa) that the re-consolidated
    # periodic copy does not keep
    assert core["e"] > bulk["e"] + 0.1 and core["p"] < 0.8 * r["p0"]
    # the boundary layer softens the wall cell: its q is the lower one at the end of the branch
    assert r["q_walls"][-1] < r["q_periodic"][-1]
    # both are sheared: q grows along the branch in both cells
    assert r["q_walls"][-1] > 0.1 * r["p0"] and r["q_periodic"][-1] > 0.3 * r["p0"]
    assert np.all(np.isfinite(r["ev_walls"])) and np.all(np.isfinite(r["ev_periodic"]))


def test_both_runs_every_call_and_raises_a_failure():
    """_both (the --jobs runner) runs every call, two at a time, and raises a failing one's error."""
    done = []
    cells_compare._both(2, [(done.append, 1), (done.append, 2)])
    assert sorted(done) == [1, 2]

    def fail(name):
        raise RuntimeError(f"{name}: exit 2")
    with pytest.raises(RuntimeError, match="periodic: exit 2"):
        cells_compare._both(2, [(done.append, 3), (fail, "periodic")])
    assert 3 in done


def test_profile_against_monte_carlo():
    """profile() (voxels binned by the distance from the nearest wall) against an independent
    Monte Carlo estimate: uniform random points in the cell, each tested against every sphere,
    binned by its own distance from the nearest wall plane (planes at the spheres' extent)."""
    rng = np.random.default_rng(7)
    n = 60
    r = rng.uniform(1e-3, 2e-3, n)
    x = rng.uniform(0.0, 0.02, (n, 3))
    parts = particles_from_arrays(np.arange(1, n + 1), r, x)
    d50 = 3e-3
    edges = (0.0, 0.25, 0.5, 1.0, 2.0, 5.0)
    pr = cells_compare.profile(parts, d50, edges=edges, h=2e-4)
    lo, hi = (x - r[:, None]).min(axis=0), (x + r[:, None]).max(axis=0)
    pts = rng.uniform(lo, hi, (200_000, 3))
    inside = np.zeros(len(pts), dtype=bool)
    for c, rad in zip(x, r):
        inside |= ((pts - c) ** 2).sum(axis=1) <= rad * rad
    near = np.minimum(pts - lo, hi - pts).min(axis=1) / d50
    for j in range(len(edges) - 1):
        sel = (near >= edges[j]) & (near < edges[j + 1])
        if sel.sum() < 2000:
            continue
        f = inside[sel].mean()
        sigma = np.sqrt(f * (1 - f) / sel.sum())
        assert pr["fraction"][j] == pytest.approx(f, abs=4 * sigma + 0.005), (edges[j], f)


@pytest.mark.slow
def test_slow_wall_servo_gives_a_uniform_sample(tmp_path):
    """The wall cell's compaction at the quick preset's wall speed cap (servo_vmax = 1 m/s)
    sweeps the loose cloud into a dense shell that jams before the core is compacted: core
    (2 d50 inside the walls) looser than the bulk (0.5 d50 inside), and carrying less than p0
    (bench/CELLS.md: measured at N = 400, core e 1.077 against bulk 0.807, core p 50 kPa). At
    the paper preset's cap, 0.1 m/s, the sample is uniform beyond the first layer (measured
    core e 0.803 against 0.799, core p 151 kPa: the N = 400 core is a cube of 2 d50)."""
    from tropdem_post.contacts import read_contacts
    from tropdem_post.particles import read_particles
    state = {}
    for vmax in ("1.0", "0.1"):
        runs = tmp_path / f"v{vmax}"
        runs.mkdir()
        cells_compare.deck("prepare", runs, {"preset": "quick", "sample": "s",
                                             "servo_vmax": vmax, "comp_max": "80"})
        samples = runs / "samples"
        pf = next(read_particles(str(samples / "s.particles.dump")))
        cf = next(read_contacts(str(samples / "s.contacts.dump")))
        d50 = float(cells_compare.json.loads((samples / "s.json").read_text())["d50"])
        state[vmax] = {k: cells_compare.interior(pf, cf, m * d50) for k, m in (("bulk", 0.5), ("core", 2.0))}
        state[vmax]["profile"] = cells_compare.profile(pf, d50, edges=(0.5, 1.0, 1.5, 3.0))["fraction"]
    fast, slow = state["1.0"], state["0.1"]
    p0 = 100e3
    assert fast["core"]["e"] > fast["bulk"]["e"] + 0.15 and fast["core"]["p"] < 0.7 * p0
    assert abs(slow["core"]["e"] - slow["bulk"]["e"]) < 0.05 and slow["core"]["p"] > 0.8 * p0
    # solid fraction 1.5-3 d50 from the walls against 0.5-1 d50: the fast compaction's shell is
    # denser than its core (measured 0.586 against 0.514), the slow one's much less (0.585
    # against 0.554)
    drop = {k: v["profile"][0] - v["profile"][2] for k, v in (("fast", fast), ("slow", slow))}
    assert drop["fast"] > 0.05 and drop["slow"] < drop["fast"] - 0.025



@pytest.mark.slow
def test_walls_and_periodic_prepared_alike(tmp_path):
    """Point 3's comparison (bench/CELLS.md, "Walls and periodic on a uniform sample") at the
    smallest size: a uniform wall sample (servo_vmax 0.1) against a sample prepared by the same
    procedure in the periodic cell (prepare_periodic, compaction max/rate 2 1/s), drained to 3 %.
    Measured 2026-12-15 at N = 400: mean |dq| 0.038 p0, max 0.083 p0, max |d eps_v| 0.0048, the
    wall cell the lower at 3 % (74 against 81 kPa). At this size the wall effect is still large
    (d50/L = 0.16): the tolerances here are this size's, not the stated tolerance of CELLS.md
    (|dq| <= 0.05 p0, |d eps_v| <= 0.003); the size effect is measured in CELLS.md (N = 1600
    to 25 600, several seeds), too slow for the suite."""
    runs = tmp_path / "runs"
    runs.mkdir()
    r = cells_compare.compare(runs, "quick", {"servo_vmax": "0.1", "comp_max": "80"},
                              prepare_periodic="2")
    p0 = r["p0"]
    # the periodic cell sheared its own sample, prepared to p0 in that cell (not the copy)
    periodic = cells_compare.json.loads((runs / "drained_periodic" / "summary.json").read_text())
    assert periodic["sample"].endswith("cells_quick_periodic_p100kPa.restart")
    assert r["periodic"]["p"][0] == pytest.approx(p0, rel=0.03)
    assert r["walls"]["p"][0] == pytest.approx(p0, rel=0.03)
    # the wall cell's e includes the gap against its flat walls (measured 1.079 against 0.937)
    e_walls, e_periodic = r["e0"]
    assert 0.05 < e_walls - e_periodic < 0.3
    assert len(r["grid"]) >= 10
    assert r["q_walls"][-1] > 0.3 * p0 and r["q_periodic"][-1] > 0.3 * p0
    # the two cells agree far better than on the copy of a wall sample compacted at 1 m/s
    # (test_walls_and_periodic_on_the_same_sample: mean 0.22 p0, max 0.35 p0 at this size)
    assert r["dq_over_p0"].mean() < 0.08
    assert r["dq_over_p0"].max() < 0.15
    assert r["dev"].max() < 0.008


def test_analyse_only_without_runs_is_an_error(tmp_path, capsys):
    """--analyse-only on a directory without the two tests: exit 2 and an ERROR naming the
    missing thermo tables (of the --tag's run names), not a traceback."""
    assert cells_compare.main(["--analyse-only", "--runs", str(tmp_path), "--tag", "_I1em3"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ERROR: --analyse-only") and "drained_walls_I1em3/thermo.txt" in err
    assert "drained_periodic_I1em3/thermo.txt" in err


def test_tag_with_other_characters_is_refused():
    """--tag goes into the run names, which the decks allow only letters, digits and '_' in:
    refused before any LAMMPS run, naming the option."""
    with pytest.raises(SystemExit) as e:
        cells_compare.main(["--tag", "_I1e-3", "--analyse-only"])
    assert e.value.code == 2


def test_deck_passes_runs_as_an_absolute_path(tmp_path, monkeypatch):
    """LAMMPS runs in runs' parent: a relative --runs passed as is would resolve there to
    runs/runs/... (measured: the samples landed in a nested folder). deck() passes it absolute."""
    seen = {}

    def fake_run(cmd, cwd, **kw):
        seen["cmd"], seen["cwd"] = cmd, cwd
        return cells_compare.subprocess.CompletedProcess(cmd, 0, "")
    monkeypatch.setattr(cells_compare.subprocess, "run", fake_run)
    monkeypatch.chdir(tmp_path)
    cells_compare.deck("prepare", Path("runs") / "x", {"N": "10"})
    runs = seen["cmd"][seen["cmd"].index("runs") + 1]
    assert Path(runs) == tmp_path / "runs" / "x" and Path(runs).is_absolute()
    assert Path(seen["cwd"]) == tmp_path / "runs"


def test_seed_average_of_two_samples():
    """seed_average: the cells' curves averaged over the samples, then compared; two samples
    whose wall q is p0/10 above and below the periodic one average to no difference."""
    grid = np.linspace(0.002, 0.03, 40)
    base = {"p0": 1e5, "q_periodic": 1e6 * grid, "ev_walls": grid / 2, "ev_periodic": grid / 2}
    a = {**base, "grid": grid, "q_walls": 1e6 * grid + 1e4}
    b = {**base, "grid": grid, "q_walls": 1e6 * grid - 1e4}
    avg = cells_compare.seed_average([a, b])
    assert np.allclose(avg["dq_over_p0"], 0, atol=1e-12) and np.allclose(avg["dev"], 0)
    one = cells_compare.seed_average([a])
    assert np.allclose(one["dq_over_p0"], 0.1)
