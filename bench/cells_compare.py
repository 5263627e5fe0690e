#!/usr/bin/env python3
"""Walls and periodic cell on the same prepared sample: a drained triaxial test in both.

The sample is prepared in the wall cell (decks/prepare.in, the paper's procedure); a copy is
made periodic by taking the wall planes as the periodic box (the spheres that touched a wall
now touch, or nearly touch, the images of those on the opposite face), and the drained deck
runs on both (`-var cell walls` on the original, `-var cell periodic -var sample <copy>`).
q-eps_a and eps_v-eps_a are compared on a common eps_a grid (the monotonic branch, to
ea_max = 3 % unless given). The wall sample's state away from its walls (`interior`: void ratio
and Love-Weber stress of a sub-volume, from the dumps) tells whether both cells start from the
same bulk state.

    .venv/bin/python bench/cells_compare.py [--preset quick] [--runs DIR] [--squeeze]
        [--prepare-periodic RATE] [--jobs 2] [--tag T] [--analyse-only] [-var NAME VALUE ...]

With --jobs 2 the two cells' preparations, then their tests, run at the same time (one LAMMPS
process each): the samples are the same as with --jobs 1, since each run is on its own.
--tag T names the tests drained_walls<T> and drained_periodic<T> (other test variables on the
same samples, e.g. `--tag _I1em3 -var inertial 1e-3`); --analyse-only reads existing runs;
--average RUNS1 RUNS2 ... compares the seed-averaged curves of several such folders.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
from tropdem_plugin.launch import lammps_command

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DECKS = ROOT / "decks"
LMP = Path(sys.executable).parent / "lmp"
sys.path.insert(0, str(ROOT / "postprocess"))
from tropdem_post.contacts import read_contacts  # noqa: E402
from tropdem_post.particles import read_particles  # noqa: E402
from tropdem_post.stress import invariants, stress_from_contacts  # noqa: E402

CONVERT = """units si
atom_style sphere
read_restart {src}
comm_modify vel yes
neighbor 1e-3 multi
fix cell all tropdem/cell
run 0 post no
variable xlo equal f_cell[1]
variable xhi equal f_cell[2]
variable ylo equal f_cell[3]
variable yhi equal f_cell[4]
variable zlo equal f_cell[5]
variable zhi equal f_cell[6]
variable bx string "x final $(v_xlo:%.17g) $(v_xhi:%.17g) y final $(v_ylo:%.17g) $(v_yhi:%.17g) z final $(v_zlo:%.17g) $(v_zhi:%.17g)"
unfix cell
change_box all ${{bx}} units box
change_box all boundary p p p
{squeeze}# the seam where the two walls' gaps meet is looser than the bulk: re-consolidate to p0 (the
# preparation's hold, with LAMMPS' box servo as the periodic decks use it)
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
compute pv all pressure NULL virial
fix comp all deform/pressure 1 x pressure {p0} 100 y pressure {p0} 100 z pressure {p0} 100 &
    normalize/pressure yes max/rate 20 remap x
fix_modify comp press pv
thermo 5000
thermo_style custom step c_pv[1] c_pv[2] c_pv[3] vol
run {hold}
unfix comp
unfix damp
unfix nve
write_restart {dst}
"""


def deck(name: str, runs: Path, variables: dict[str, str]) -> None:
    runs = runs.resolve()             # LAMMPS runs in runs' parent: a relative path would nest
    args = ["-in", str(DECKS / f"{name}.in"), "-nocite", "-log", "none",
            "-var", "deckdir", str(DECKS), "-var", "runs", str(runs)]
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    cmd = lammps_command(args, bin_dir=LMP.parent)
    proc = subprocess.run(cmd, cwd=runs.parent, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"{name} {variables}: exit {proc.returncode}\n{proc.stdout[-3000:]}")


def thermo(path: Path) -> dict[str, np.ndarray]:
    lines = path.read_text().splitlines()
    names = lines[0].lstrip("#").split()
    data = np.array([ln.split() for ln in lines[1:] if ln and not ln.startswith("#")], dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}


SQUEEZE = """# close the seam where the two walls' gaps meet: scale the box to the wall sample's bulk
# void ratio (affinely), relax at that volume, then re-consolidate to p0 as below
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
fix sq all deform 1 x scale {s:.17g} y scale {s:.17g} z scale {s:.17g} remap x
run {hold}
unfix sq
run {hold}
unfix damp
unfix nve
"""


def periodic_copy(runs: Path, sample: str, p0: float, hold: int = 30000,
                  bulk_e: float | None = None) -> str:
    """Write runs/samples/<sample>_periodic.{restart,vars}: the wall sample with the wall planes
    as its periodic box, re-consolidated to p0 for `hold` steps; returns its name. With bulk_e,
    the box is first scaled to that void ratio (SQUEEZE)."""
    samples = runs / "samples"
    dst = f"{sample}_periodic"
    script = samples / f"in.{dst}"
    squeeze = ""
    if bulk_e is not None:
        e_walls = float(json.loads((samples / f"{sample}.json").read_text())["e"])
        squeeze = SQUEEZE.format(s=((1 + bulk_e) / (1 + e_walls)) ** (1 / 3), hold=hold // 2)
    script.write_text(CONVERT.format(src=samples / f"{sample}.restart", squeeze=squeeze,
                                     dst=samples / f"{dst}.restart", p0=p0, hold=hold))
    proc = subprocess.run(lammps_command(["-nocite", "-log", "none", "-in", str(script)],
                                         bin_dir=LMP.parent),
                          cwd=samples, text=True, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    if proc.returncode != 0:
        raise RuntimeError(f"conversion failed:\n{proc.stdout[-3000:]}")
    shutil.copy(samples / f"{sample}.vars", samples / f"{dst}.vars")
    return dst


def _voxels(x, r, lo, hi, h: float | None = None):
    """Solid voxels of the box [lo, hi] (voxel size about h, default d_min/8): a boolean grid,
    True where the voxel centre lies inside a sphere, and the voxel-centre coordinates per axis."""
    h = float(h or r.min() / 4.0)
    n = np.ceil((hi - lo) / h).astype(int)
    step = (hi - lo) / n
    solid = np.zeros(n, dtype=bool)
    axes = [lo[k] + (np.arange(n[k]) + 0.5) * step[k] for k in range(3)]
    for c, rad in zip(x, r):
        a = [np.searchsorted(axes[k], c[k] - rad) for k in range(3)]
        b = [np.searchsorted(axes[k], c[k] + rad) for k in range(3)]
        if any(b[k] <= a[k] for k in range(3)):
            continue
        gx, gy, gz = (axes[k][a[k]:b[k]] - c[k] for k in range(3))
        inside = gx[:, None, None] ** 2 + gy[None, :, None] ** 2 + gz[None, None, :] ** 2 <= rad * rad
        solid[a[0]:b[0], a[1]:b[1], a[2]:b[2]] |= inside
    return solid, axes


PROFILE_EDGES = (0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0)


def profile(particles, d50: float, edges=PROFILE_EDGES, h: float | None = None) -> dict:
    """Solid fraction against the distance from the nearest wall (the wall planes taken as the
    particles' extent, as interior()): the voxels of the whole cell binned by that distance, in
    units of d50 between `edges` (the last bin ends at the centre if it is nearer). Returns
    edges and fraction (NaN for an empty bin)."""
    x, r = particles.x, particles.radius
    lo, hi = (x - r[:, None]).min(axis=0), (x + r[:, None]).max(axis=0)
    solid, axes = _voxels(x, r, lo, hi, h)
    dist = [np.minimum(a - lo[k], hi[k] - a) for k, a in enumerate(axes)]
    near = np.minimum(np.minimum(dist[0][:, None, None], dist[1][None, :, None]),
                      dist[2][None, None, :]) / d50
    k = np.digitize(near, edges) - 1
    frac = np.array([solid[k == j].mean() if np.any(k == j) else np.nan
                     for j in range(len(edges) - 1)])
    return {"edges": np.asarray(edges), "fraction": frac}


def interior(particles, contacts, margin: float, h: float | None = None) -> dict:
    """Void ratio and Love–Weber stress of the sub-volume of a wall-cell frame at `margin` (m)
    from every wall, away from the boundary layer.

    The wall planes are taken as the particles' extent (min x − r, max x + r per axis: every wall
    carries spheres). e = V/V_s − 1 with V_s the solid volume inside the sub-volume (voxels of
    size h, default d_min/8, exact up to the voxel size); the stress is the particle-centred
    average σ = (1/V) Σ_c w_c f_c ⊗ d_c, w = 1 for a contact between two spheres centred inside,
    1/2 with one inside (each sphere centred in V carries half of each of its contacts, the
    contact point being midway). Returns e, p, q_axi (Pa) and the sub-volume's edge lengths."""
    x, r = particles.x, particles.radius
    lo = (x - r[:, None]).min(axis=0) + margin
    hi = (x + r[:, None]).max(axis=0) - margin
    if np.any(hi <= lo):
        raise ValueError(f"margin {margin} m leaves no interior")
    solid, _ = _voxels(x, r, lo, hi, h)
    e = 1.0 / solid.mean() - 1.0
    centre_in = {int(i) for i, c in zip(particles.ids, x) if np.all(c > lo) and np.all(c < hi)}
    w = 0.5 * (np.fromiter((int(i) in centre_in for i in contacts.id1), float, len(contacts))
               + np.fromiter((int(i) in centre_in for i in contacts.id2), float, len(contacts)))
    keep = w > 0
    sub = contacts.select(keep)
    weighted = dataclasses.replace(sub, force=sub.force * w[keep][:, None])
    inv = invariants(stress_from_contacts(weighted, float(np.prod(hi - lo))))
    return {"e": e, "p": inv["p"], "q": inv["q_axi"], "size": hi - lo}


def interior_curve(run: Path, margin: float) -> dict[str, np.ndarray]:
    """interior() at every dump frame of a wall-cell run, with ε_a from the thermo table."""
    t = thermo(run / "thermo.txt")
    rows = []
    for pf, cf in zip(read_particles(str(run / "particles.*.dump")),
                      read_contacts(str(run / "contacts.*.dump"))):
        if pf.timestep != cf.timestep:
            raise RuntimeError(f"{run}: particle and contact dumps out of step")
        k = np.flatnonzero(t["step"] == pf.timestep)
        if k.size == 0:
            continue
        s = interior(pf, cf, margin)
        rows.append((pf.timestep, t["ea"][k[0]], s["e"], s["p"], s["q"], t["q"][k[0]], t["e"][k[0]]))
    rows.sort()
    names = ("step", "ea", "e", "p", "q", "q_cell", "e_cell")
    return {n: np.array([r[j] for r in rows]) for j, n in enumerate(names)}


def sample_name(preset: str, p0: float, cell: str = "walls") -> str:
    """The name of a cell's prepared sample (runs/samples/<name>.restart), whatever the decks'
    own naming."""
    return f"cells_{preset}_{cell}_p{p0 / 1e3:g}kPa"


def run_name(cell: str, tag: str = "") -> str:
    """The run name of a cell's drained test."""
    return f"drained_{cell}{tag}"


def _both(jobs: int, calls: list) -> None:
    """Run the (function, *args) calls, `jobs` at a time; the first failure is raised."""
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for f in [pool.submit(*c) for c in calls]:
            f.result()


def compare(runs: Path, preset: str = "quick", extra: dict[str, str] | None = None,
            squeeze: bool = False, prepare_periodic: str | None = None, jobs: int = 1,
            tag: str = "") -> dict:
    """Prepare (if needed), convert, run both cells; returns the curves and their differences.
    With prepare_periodic (a max/rate, 1/s), the periodic cell's sample is not a copy of the
    wall sample but prepared by the same procedure in the periodic cell (prepare.in -var cell
    periodic, that servo_rate in the compaction only). jobs: LAMMPS runs at a time (1 or 2)."""
    extra = dict(extra or {})
    # the monotonic branch only, to a few % of axial strain
    extra.setdefault("ea_max", "0.03")
    for k in ("loop1", "loop2", "loop3"):
        extra.setdefault(k, "1")
    p0 = float(extra.get("p0", "100e3"))
    # the wall sample named here, so that both cells start from it whatever the decks' naming
    sample = sample_name(preset, p0)
    preps = []
    if not (runs / "samples" / f"{sample}.restart").exists():
        preps.append((deck, "prepare", runs, {"preset": preset, "sample": sample, **extra}))
    conv = None
    if prepare_periodic is not None:
        conv = sample_name(preset, p0, "periodic")
        if not (runs / "samples" / f"{conv}.restart").exists():
            preps.append((deck, "prepare", runs, {"preset": preset, **extra, "cell": "periodic",
                                                  "sample": conv, "servo_rate": prepare_periodic}))
    _both(jobs, preps)
    bulk_e = None
    if squeeze:
        samples = runs / "samples"
        d50 = float(json.loads((samples / f"{sample}.json").read_text())["d50"])
        bulk_e = interior(next(read_particles(str(samples / f"{sample}.particles.dump"))),
                          next(read_contacts(str(samples / f"{sample}.contacts.dump"))),
                          0.5 * d50)["e"]
    if conv is None:
        conv = periodic_copy(runs, sample, p0, bulk_e=bulk_e)
    base = {"preset": preset, **extra}
    _both(jobs, [(deck, "triaxial_drained", runs, {**base, "sample": sample,
                                                   "name": run_name("walls", tag)}),
                 (deck, "triaxial_drained", runs, {**base, "cell": "periodic", "sample": conv,
                                                   "name": run_name("periodic", tag)})])
    return analyse(runs, sample, p0, tag)


def analyse(runs: Path, sample: str, p0: float, tag: str = "", state: bool = True) -> dict:
    """The curves of runs/drained_walls<tag> and runs/drained_periodic<tag> on a common ε_a
    grid, their differences, and (state) the wall sample's bulk and core state at the start of
    shear."""
    w = thermo(runs / run_name("walls", tag) / "thermo.txt")
    p = thermo(runs / run_name("periodic", tag) / "thermo.txt")
    # monotonic loading part (before the first unload-reload loop)
    out = {"walls": w, "periodic": p, "p0": p0}
    grid = np.linspace(0.002, min(w["ea"].max(), p["ea"].max()), 40)

    def first_branch(t):
        k = int(np.argmax(np.diff(t["ea"]) < 0)) or len(t["ea"])
        return t["ea"][:k + 1], t

    res = {}
    for name, t in (("walls", w), ("periodic", p)):
        ea, _ = first_branch(t)
        k = len(ea)
        res[name] = {c: np.interp(grid[grid <= ea.max()], ea, t[c][:k]) for c in ("q", "ev")}
    m = min(len(res["walls"]["q"]), len(res["periodic"]["q"]))
    out["grid"] = grid[:m]
    out["dq_over_p0"] = np.abs(res["walls"]["q"][:m] - res["periodic"]["q"][:m]) / p0
    out["dev"] = np.abs(res["walls"]["ev"][:m] - res["periodic"]["ev"][:m])
    out["e0"] = (w["e"][0], p["e"][0])
    out["q_walls"], out["q_periodic"] = res["walls"]["q"][:m], res["periodic"]["q"][:m]
    out["ev_walls"], out["ev_periodic"] = res["walls"]["ev"][:m], res["periodic"]["ev"][:m]
    if not state:
        return out
    # the wall sample's state away from the walls at the start of shear: "bulk" leaves out the
    # gap against the flat walls (0.5 d50: the first layer of centres), "core" 2 d50
    d50 = float(json.loads((runs / "samples" / f"{sample}.json").read_text())["d50"])
    run = runs / run_name("walls", tag)
    out["run"] = run
    first = (next(read_particles(str(run / "particles.0.dump"))),
             next(read_contacts(str(run / "contacts.0.dump"))))
    out["d50"], out["L"] = d50, float(np.cbrt(w["volume"][0]))
    for key, margin in (("bulk", 0.5), ("core", 2.0)):
        try:
            out[key] = interior(*first, margin * d50)
        except ValueError:
            out[key] = None
    out["profile"] = profile(first[0], d50)
    return out


def seed_average(results: list[dict]) -> dict:
    """The comparison of the seed-averaged curves: each cell's q and ε_v averaged over the
    results (of analyse, one per sample) on the grid they share, and the same differences."""
    top = min(r["grid"][-1] for r in results)
    grid = results[0]["grid"][results[0]["grid"] <= top + 1e-12]
    mean = {c: np.mean([np.interp(grid, r["grid"], r[c]) for r in results], axis=0)
            for c in ("q_walls", "q_periodic", "ev_walls", "ev_periodic")}
    p0 = results[0]["p0"]
    return {"grid": grid, "p0": p0, **mean,
            "dq_over_p0": np.abs(mean["q_walls"] - mean["q_periodic"]) / p0,
            "dev": np.abs(mean["ev_walls"] - mean["ev_periodic"])}


def gaps(r: dict) -> dict:
    """The measures of the tolerance and of CELLS.md's tables from a comparison (of analyse or
    seed_average), in units of p0 unless named: |Δq| over the grid, beyond ε_a = 0.5 % and 1 %
    (None without grid points there), the signed gap (walls − periodic), max |Δε_v|, and the
    wall q peak before ε_a = 0.2 % (Pa; None without the wall thermo rows)."""
    dq, grid = r["dq_over_p0"], r["grid"]
    late, later = grid > 0.005, grid > 0.01
    signed = (r["q_walls"] - r["q_periodic"]) / r["p0"]
    w = r.get("walls")
    start = w["ea"] < 0.002 if w is not None else np.zeros(0, bool)
    return {"max": dq.max(), "mean": dq.mean(), "first": dq[0], "last": dq[-1],
            "max_late": dq[late].max(), "mean_late": dq[late].mean(),
            "max_later": dq[later].max() if later.any() else None,
            "signed": signed.mean(), "signed_late": signed[late].mean(), "dev": r["dev"].max(),
            "peak_start": w["q"][start].max() if start.any() else None}


def table_row(r: dict, var: list) -> str:
    """The comparison as a row of bench/CELLS.md's tables (N and seed from the -var list)."""
    v, g, core = dict(var), gaps(r), r["core"]
    cells = [v.get("N", "–"), v.get("seed", "–"), f"{r['d50'] / r['L']:.3f}",
             f"{r['e0'][0]:.3f} ({core['e']:.3f})" if core else f"{r['e0'][0]:.3f}",
             f"{core['p'] / 1e3:.0f}" if core else "–", f"{r['e0'][1]:.3f}",
             f"{g['max']:.3f} ({g['max_late']:.3f}; "
             + (f"{g['max_later']:.3f})" if g["max_later"] is not None else "–)"),
             f"{g['mean']:.3f} ({g['mean_late']:.3f})", f"{g['first']:.3f}", f"{g['last']:.3f}",
             f"{g['dev']:.4f}", f"{r['q_walls'][-1] / 1e3:.0f} / {r['q_periodic'][-1] / 1e3:.0f}",
             f"{g['signed_late']:+.3f}".replace("-", "−"),
             f"{g['peak_start'] / 1e3:.0f}" if g["peak_start"] is not None else "–"]
    return "| " + " | ".join(str(c) for c in cells) + " |"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--preset", default="quick")
    ap.add_argument("--runs", default=str(ROOT / "runs" / "cells_compare"))
    ap.add_argument("--squeeze", action="store_true",
                    help="scale the periodic copy to the wall sample's bulk e before re-consolidating")
    ap.add_argument("--prepare-periodic", metavar="RATE",
                    help="prepare the periodic sample in the periodic cell (compaction max/rate RATE, 1/s) "
                         "instead of copying the wall sample")
    ap.add_argument("--jobs", type=int, choices=(1, 2), default=1,
                    help="LAMMPS runs at a time: 2 runs the two cells side by side")
    ap.add_argument("--tag", default="", help="suffix of the two tests' run names")
    ap.add_argument("--analyse-only", action="store_true",
                    help="run nothing: read the two tests already in --runs")
    ap.add_argument("--average", nargs="+", metavar="RUNS",
                    help="run nothing: compare the seed-averaged curves of these --runs folders")
    ap.add_argument("-var", nargs=2, action="append", default=[], metavar=("NAME", "VALUE"))
    args = ap.parse_args(argv)
    # run names: letters, digits and '_' (the decks' tropdem_deck options check)
    if args.tag and not args.tag.replace("_", "").isalnum():
        ap.error(f"--tag {args.tag}: a run name may only hold letters, digits and '_'")
    # absolute: LAMMPS runs in runs' parent and gets it as -var runs
    runs = Path(args.runs).resolve()
    p0 = float(dict(args.var).get("p0", "100e3"))
    if args.average:
        a = seed_average([analyse(Path(d), sample_name(args.preset, p0), p0, args.tag, state=False)
                          for d in args.average])
        g = gaps(a)
        print(f"seed-averaged curves of {len(args.average)} samples per cell: mean |dq|/p0 = "
              f"{g['mean']:.3f}, max {g['max']:.3f} (beyond eps_a = 0.005: {g['max_late']:.3f}), "
              f"mean (q walls - q periodic)/p0 beyond 0.005 {g['signed_late']:+.3f}, "
              f"max |d eps_v| = {g['dev']:.4f}")
        return 0
    if args.analyse_only:
        tables = [runs / run_name(c, args.tag) / "thermo.txt" for c in ("walls", "periodic")]
        missing = [str(t) for t in tables if not t.is_file()]
        if missing:
            print(f"ERROR: --analyse-only: no test to read: {', '.join(missing)} missing", file=sys.stderr)
            return 2
        r = analyse(runs, sample_name(args.preset, p0), p0, args.tag)
    else:
        runs.mkdir(parents=True, exist_ok=True)
        r = compare(runs, args.preset, dict(args.var), squeeze=args.squeeze,
                    prepare_periodic=args.prepare_periodic, jobs=args.jobs, tag=args.tag)
    print(f"size: d50/L = {r['d50'] / r['L']:.4f} (L = cube root of the wall cell's volume)")
    print(f"e0 walls {r['e0'][0]:.4f} periodic {r['e0'][1]:.4f}")
    for key in ("bulk", "core"):
        if r[key] is not None:
            print(f"wall sample {key} ({'0.5' if key == 'bulk' else '2'} d50 from the walls): "
                  f"e {r[key]['e']:.3f}, p {r[key]['p'] / 1e3:.1f} kPa")
    pr = r["profile"]
    print("wall sample's solid fraction against the distance from the nearest wall (d50):")
    print(" ".join(f"{a:g}-{b:g}: {f:.3f}" for a, b, f in zip(pr["edges"][:-1], pr["edges"][1:],
                                                            pr["fraction"])))
    print("| eps_a | q walls (kPa) | q periodic (kPa) | eps_v walls | eps_v periodic |")
    print("|---|---|---|---|---|")
    for k in range(0, len(r["grid"]), 4):
        print(f"| {r['grid'][k]:.4f} | {r['q_walls'][k] / 1e3:.1f} | {r['q_periodic'][k] / 1e3:.1f} | "
              f"{r['ev_walls'][k]:.4f} | {r['ev_periodic'][k]:.4f} |")
    g = gaps(r)
    print(f"max |dq|/p0 = {g['max']:.3f} (mean {g['mean']:.3f}, "
          f"at eps_a = {r['grid'][-1]:.4f}: {g['last']:.3f}), max |d eps_v| = {g['dev']:.4f}")
    # the wall cell's q overshoots in the first few 0.1 % of strain at large N: the branch
    # beyond eps_a = 0.5 % separately, and the sign of the gap (walls minus periodic)
    print(f"beyond eps_a = 0.005: max |dq|/p0 = {g['max_late']:.3f} (mean {g['mean_late']:.3f}); "
          f"mean (q walls - q periodic)/p0 = {g['signed']:+.3f} ({g['signed_late']:+.3f} beyond 0.005)")
    if g["max_later"] is not None:
        print(f"beyond eps_a = 0.01: max |dq|/p0 = {g['max_later']:.3f}")
    if g["peak_start"] is not None:
        print(f"|dq|/p0 at eps_a = {r['grid'][0]:.4f}: {g['first']:.3f}; wall q peak before "
              f"eps_a = 0.002: {g['peak_start'] / 1e3:.1f} kPa")
    print("CELLS.md row (N | seed | d50/L | e walls (core) | core p (kPa) | e periodic | max |dq|/p0 "
          "(beyond 0.5 %; 1 %) | mean |dq|/p0 (beyond 0.5 %) | |dq|/p0 at the first point | at the last "
          "| max |d eps_v| | q walls / periodic at the last point (kPa) | mean (q_w - q_p)/p0 beyond 0.5 % "
          "| wall q peak before 0.2 % (kPa)):")
    print(table_row(r, args.var))
    ic = interior_curve(r["run"], 0.5 * r["d50"])
    qp = np.interp(ic["ea"], r["periodic"]["ea"], r["periodic"]["q"])
    print("wall cell at 0.5 d50 from the walls (dump frames) vs the periodic cell:")
    print("| eps_a | e | p (kPa) | q (kPa) | q walls (kPa) | q periodic (kPa) |")
    print("|---|---|---|---|---|---|")
    for k in range(len(ic["ea"])):
        print(f"| {ic['ea'][k]:.4f} | {ic['e'][k]:.3f} | {ic['p'][k] / 1e3:.1f} | {ic['q'][k] / 1e3:.1f} | "
              f"{ic['q_cell'][k] / 1e3:.1f} | {qp[k] / 1e3:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
