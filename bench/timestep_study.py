#!/usr/bin/env python3
"""Time-step study: how large may dtfactor be in dt = dtfactor r_min sqrt(8 rho/(3 E_max))?

Runs the decks themselves (decks/prepare.in, decks/triaxial_drained.in) through bench/lmp.py's
launcher and reads their outputs with tropdem_post, for a list of factors:

* preparation at each factor (quick; paper: at 0.4 only): does it reach equilibrium, with which
  e, p, Z;
* a drained test from ONE sample (prepared at the reference factor 0.2) at each factor: q, ev
  and the mechanical coordination Z_m against time (the strain path is erate * time whatever
  dt is), their RMS differences to the 0.2 run, the kinetic energy and the unbalanced-force
  ratio of the dumped frames;
* two yardsticks at 0.2: a sample of another seed (sample-to-sample scatter) and the same
  sample at dtfactor 0.2 (1 + 1e-6) (a round-off-size perturbation: how far a sheared packing's
  trajectory departs by itself).

    .venv/bin/python bench/timestep_study.py --level quick     # ~1 min
    .venv/bin/python bench/timestep_study.py --level paper     # N = 5100, I = 1e-3, to 5 %: ~30 min
    .venv/bin/python bench/timestep_study.py --report          # only write the report's section

Each level's numbers go to bench/_packings/timestep/<level>.json (git-ignored); the section
"timestep" of bench/RESULTS.md (bench/results.py) is written from every level found there; a
level without its numbers here keeps its table as last written. What the columns mean and the
choice made from them: docs/performance.md.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from lmp import LammpsError, run_lammps  # noqa: E402
from results import RESULTS, section, write_section  # noqa: E402

import tropdem_post as tp  # noqa: E402
from tropdem_post.thermo import read_thermo  # noqa: E402

ROOT = HERE.parent
DECKS = ROOT / "decks"
WORK = HERE / "_packings" / "timestep"
REF = 0.2
PERTURB = 1e-6
SEED_A, SEED_B = 12345, 54321

LEVELS = {
    # quick preset: N = 400, D_max/D_min = 4, I = 2e-3, to 5 % with one unload-reload loop
    "quick": {"preset": "quick", "vars": {}, "factors": [0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9,
                                                            1.0, 1.2], "prepare_at": "all"},
    # paper sample (N = 5100, D_max/D_min = 10, mixture) drained at I = 1e-3 to 5 %, no loop
    "paper": {"preset": "paper", "vars": {"inertial": 1e-3, "ea_max": 0.05, "nframes": 10,
                                          "nthermo": 400},
              "factors": [0.2, 0.3, 0.4, 0.5, 0.6], "prepare_at": [0.4]},
}


def deck(which: str, runs: Path, preset: str, timeout: float = 7200, **variables):
    """One deck through bench/lmp.py's launcher; returns (ok, loop time s, steps, output)."""
    v = {"deckdir": DECKS, "runs": runs, "preset": preset}
    v.update(variables)
    try:
        res = run_lammps(f"include {DECKS / (which + '.in')}\n", runs,
                         name=f"in.{variables.get('name', variables.get('sample', which))}",
                         variables=v, timeout=timeout)
    except LammpsError as exc:
        return False, float("nan"), 0, str(exc)
    loop = sum(r["loop"] for r in res.runs)
    steps = sum(r["steps"] for r in res.runs)
    return True, loop, steps, res.output


def frames(rundir: Path) -> dict:
    """Kinetic energy (translational, J) and unbalanced-force ratio (mean |F| over mean contact
    normal force) of every dumped frame of a run."""
    rho = 2710.0
    ke, ufr, steps = [], [], []
    parts = list(tp.read_particles(rundir / "particles.*.dump"))
    conts = list(tp.read_contacts(rundir / "contacts.*.dump"))
    for p, c in zip(parts, conts):
        m = rho * 4.0 / 3.0 * math.pi * p.radius ** 3
        v2 = p.extra["vx"] ** 2 + p.extra["vy"] ** 2 + p.extra["vz"] ** 2
        f = np.sqrt(p.extra["fx"] ** 2 + p.extra["fy"] ** 2 + p.extra["fz"] ** 2)
        fn = float(np.mean(c.fn)) if len(c) else float("nan")
        ke.append(float(0.5 * np.sum(m * v2)))
        ufr.append(float(np.mean(f) / fn) if fn > 0 else float("nan"))
        steps.append(p.timestep)
    return {"ke": ke, "ufr": ufr, "frame_steps": steps}


def drained(level: str, runs: Path, sample: str, factor: float, label: str) -> dict:
    cfg = LEVELS[level]
    ok, loop, steps, out = deck("triaxial_drained", runs, cfg["preset"], sample=sample,
                                name=label, dtfactor=repr(factor), dt_unstable="yes",
                                **cfg["vars"])
    r = {"label": label, "factor": factor, "sample": sample, "ok": ok, "loop": loop,
         "steps": steps}
    rundir = runs / label
    if not ok:
        r["error"] = [ln for ln in out.splitlines() if "ERROR" in ln][:2]
        return r
    t = read_thermo(rundir / "thermo.txt")
    for k in ("time", "ea", "ev", "q", "p", "zm", "e", "inum", "sxx", "syy"):
        r[k] = t[k].to_numpy().tolist()
    r.update(frames(rundir))
    finite = np.all(np.isfinite(np.asarray(r["q"]))) and np.all(np.isfinite(np.asarray(r["ke"])))
    r["ok"] = bool(finite)
    return r


def prepare(level: str, runs: Path, sample: str, factor: float, seed: int) -> dict:
    cfg = LEVELS[level]
    extra = {k: v for k, v in cfg["vars"].items() if k not in ("ea_max", "nframes", "nthermo")}
    ok, loop, steps, out = deck("prepare", runs, cfg["preset"], sample=sample, seed=seed,
                                dtfactor_prep=repr(factor), dt_unstable="yes", **extra)
    r = {"sample": sample, "factor": factor, "seed": seed, "ok": ok, "loop": loop, "steps": steps,
         "warning": any("no equilibrium" in ln for ln in out.splitlines())}
    js = runs / "samples" / f"{sample}.json"
    if ok and js.exists():
        s = json.loads(js.read_text())
        r.update({k: s.get(k) for k in ("e", "p", "Z", "Zm", "fine_fraction")})
    elif not ok:
        r["error"] = [ln for ln in out.splitlines() if "ERROR" in ln][:2]
    return r


def compare(a: dict, ref: dict) -> dict:
    """RMS differences of q (over max q of the reference), ev and Z_m on the reference's times."""
    if not a.get("ok") or not ref.get("ok"):
        return {}
    t = np.asarray(ref["time"])
    tt = t[t <= min(t[-1], a["time"][-1])]
    def d(key):
        x = np.interp(tt, a["time"], a[key])
        y = np.interp(tt, ref["time"], ref[key])
        return float(np.sqrt(np.mean((x - y) ** 2)))
    qmax = float(np.max(np.abs(ref["q"])))
    return {"dq": d("q") / qmax, "dev": d("ev"), "dzm": d("zm"),
            "qpeak": float(np.max(a["q"])) / qmax, "s3err": sigma3_error(a)}


def sigma3_error(r: dict, p0: float = 100e3) -> float:
    """Largest |sigma_lateral / p0 - 1| once the axial strain exceeds 0.5 % (the wall servo's lag)."""
    late = np.asarray(r["ea"]) > 0.005
    return float(max(np.max(np.abs(np.asarray(r[s])[late] / p0 - 1)) for s in ("sxx", "syy")))


def run_level(level: str) -> dict:
    cfg = LEVELS[level]
    runs = WORK / level
    runs.mkdir(parents=True, exist_ok=True)
    t0 = _dt.datetime.utcnow()
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    preps = []
    for name, seed in (("A", SEED_A), ("B", SEED_B)):
        if not (runs / "samples" / f"{name}.restart").exists():
            preps.append(prepare(level, runs, name, REF, seed))
            log(f"{level}: prepared {name}: {preps[-1]}")
    at = cfg["factors"] if cfg["prepare_at"] == "all" else cfg["prepare_at"]
    for f in at:
        preps.append(prepare(level, runs, f"A_f{round(f * 100)}", f, SEED_A))
        log(f"{level}: prepare at {f}: {preps[-1]}")
    tests = [drained(level, runs, "A", REF, "ref"),
             drained(level, runs, "B", REF, "seedB"),
             drained(level, runs, "A", REF * (1 + PERTURB), "perturbed")]
    for f in cfg["factors"]:
        if f == REF:
            continue
        tests.append(drained(level, runs, "A", f, f"f{round(f * 100)}"))
        log(f"{level}: drained at {f}: ok {tests[-1]['ok']} loop {tests[-1]['loop']:.1f} s")
        if not tests[-1]["ok"]:
            break
    ref = tests[0]
    for r in tests:
        r["cmp"] = compare(r, ref)
    load = Path("/proc/loadavg").read_text().split()[:3]
    data = {"level": level, "date": t0.strftime("%Y-%m-%d %H:%M"), "commit": commit,
            "load": " ".join(load), "vars": cfg["vars"], "preps": preps, "tests": tests}
    (WORK / f"{level}.json").write_text(json.dumps(data))
    return data


def log(msg: str) -> None:
    print(f"[{_dt.datetime.utcnow():%H:%M:%S}] {msg}", flush=True)


# ------------------------------------------------------------------------------------------
# report

def _f(x, fmt="{:.3g}"):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else fmt.format(x)


def level_table(d: dict) -> list[str]:
    L = []
    tests = d["tests"]
    ref = tests[0]
    L.append(f"**{d['level']}** (`-var preset {d['level']}`"
             + "".join(f" `-var {k} {v}`" for k, v in d["vars"].items())
             + f"; {d['date']} UTC, commit {d['commit']}, load average {d['load']} after). "
             "Drained test from sample A (prepared at 0.2), differences against the 0.2 run "
             "on its times: RMS of Δq over max q, RMS of Δε_v, RMS of ΔZ_m; KE and the "
             "unbalanced-force ratio (mean |F| / mean contact f_n) of the dumped frames "
             "(median over the frames after the first); max |σ3/p0 − 1|: the lateral walls' servo "
             "error once ε_a > 0.5 %; cost: LAMMPS loop time of the test.\n")
    L.append("| run | dtfactor | completed | steps | loop time (s) | time / 0.2 run | RMS Δq / q_max | peak q / 0.2 run | RMS Δε_v | RMS ΔZ_m | max \\|σ3/p0 − 1\\| | KE (median, J) | ufr (median) | ufr (max) |")
    L.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    names = {"ref": "reference", "seedB": "yardstick: seed B", "perturbed": "yardstick: 0.2 (1 + 1e-6)"}
    for r in tests:
        c = r.get("cmp", {})
        ke = r.get("ke", [])[1:]
        uf = r.get("ufr", [])[1:]
        L.append(f"| {names.get(r['label'], 'study')} | {r['factor']:.7g} | {'yes' if r['ok'] else 'NO'} | "
                 f"{r['steps']} | {_f(r['loop'], '{:.1f}')} | "
                 f"{_f(r['loop'] / ref['loop'] if r['ok'] else None, '{:.2f}')} | "
                 f"{_f(c.get('dq'))} | {_f(c.get('qpeak'), '{:.3f}')} | {_f(c.get('dev'))} | "
                 f"{_f(c.get('dzm'))} | {_f(c.get('s3err'))} | "
                 f"{_f(float(np.median(ke)) if ke else None)} | "
                 f"{_f(float(np.median(uf)) if uf else None)} | {_f(max(uf) if uf else None)} |")
    if d["preps"]:
        L.append("\nPreparation (`decks/prepare.in`) at each factor, seed A: whether it reached "
                 "equilibrium (no `no equilibrium` warning), steps, and the sample.\n")
        L.append("| sample | dtfactor | completed | equilibrium | steps | loop time (s) | e | p (kPa) | Z | Z_m |")
        L.append("|---|---|---|---|---|---|---|---|---|---|")
        for p in d["preps"]:
            L.append(f"| {p['sample']} | {p['factor']:.3g} | {'yes' if p['ok'] else 'NO'} | "
                     f"{'no' if p.get('warning') or not p['ok'] else 'yes'} | {p['steps']} | "
                     f"{_f(p['loop'], '{:.1f}')} | {_f(p.get('e'), '{:.4f}')} | "
                     f"{_f(p['p'] / 1e3 if p.get('p') is not None else None, '{:.1f}')} | "
                     f"{_f(p.get('Z'), '{:.3f}')} | {_f(p.get('Zm'), '{:.3f}')} |")
    return L


def kept_level(level: str, old: str | None) -> str | None:
    """A level's block ("**level** (" up to the next level's) in the section as last written."""
    i = old.find(f"**{level}** (") if old else -1
    if i < 0:
        return None
    ends = [e for e in (old.find(f"**{o}** (", i + 1) for o in LEVELS if o != level) if e > i]
    return old[i:min(ends + [len(old)])].rstrip() + "\n"


def report(old: str | None = None) -> str:
    """The section: each level's tables from its raw numbers, else as in old (the section as
    last written), else "not run"."""
    L = ["## Time step\n",
         "Written by `bench/timestep_study.py --level quick paper` (raw numbers in "
         "`bench/_packings/timestep/`). dt = dtfactor r_min √(8ρ/(3 E_max)); what the columns "
         "mean and the factors chosen from them: [docs/performance.md](../docs/performance.md"
         "#time-step).\n"]
    for level in ("quick", "paper"):
        p = WORK / f"{level}.json"
        if p.exists():
            L.extend(level_table(json.loads(p.read_text())))
            L.append("")
        else:
            L.append(kept_level(level, old) or f"**{level}** (not run).\n")
    return "\n".join(L) + "\n"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--level", choices=sorted(LEVELS), nargs="+", default=[])
    ap.add_argument("--factors", type=float, nargs="+", help="override the level's factors")
    ap.add_argument("--report", action="store_true", help="only write the report's section")
    args = ap.parse_args(argv)
    for level in args.level:
        if args.factors:
            LEVELS[level]["factors"] = args.factors
        run_level(level)
    for level in LEVELS:      # comparisons of runs stored before a column was added
        path = WORK / f"{level}.json"
        if path.exists():
            d = json.loads(path.read_text())
            for r in d["tests"]:
                r["cmp"] = compare(r, d["tests"][0])
            path.write_text(json.dumps(d))
    write_section("timestep", report(section("timestep", RESULTS)), RESULTS)
    log(f"written the timestep section of {RESULTS}")


if __name__ == "__main__":
    main()
