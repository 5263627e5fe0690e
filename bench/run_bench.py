#!/usr/bin/env python3
"""tropdem benchmarks: pair granular/tropdem against LAMMPS' pair granular with the same
physics and against gran/hooke/history, on the same packings, and the decks' time to solution
(bench/deck_times.py); writes their sections of bench/RESULTS.md (bench/results.py: each
script rewrites only its own section).

    .venv/bin/python bench/run_bench.py            # full run (make bench): ~15 min on 2 cores
                                                   # (with the quick decks on 1 and 2 ranks)
                                                   # once the packings and settled states are
                                                   # cached in bench/_packings/ (the first run
                                                   # builds them: ~45 min more, mostly N = 80 000)
    .venv/bin/python bench/run_bench.py --quick    # N = 5100 only, 3 repeats, 1-2 ranks, ~3 min
    .venv/bin/python bench/run_bench.py --decks [--decks-paper] [--campaign-logs DIR]
        # only the decks' time to solution (its section, bench/deck_times.py): the quick
        # decks on 1 and 2 ranks (also part of the full run unless --no-decks); the paper-size
        # ones with --decks-paper (hours); a campaign's logs read with --campaign-logs
    .venv/bin/python bench/run_bench.py --ab v0=DIR v1=DIR [--sizes 5100]
        # the tropdem models with two or more builds of the plugin (directories that hold a
        # tropdemplugin.so), interleaved; pair granular as the reference. Writes
        # bench/_packings/results/ab_<time>.md (what an optimisation gained)

Every timed run is one LAMMPS process; the numbers are those of LAMMPS' timing breakdown of
the timed run (`timer full`). Runs are interleaved: each repeat runs every case once, in a
shuffled order (fixed seed), so that a busy period of the (shared) machine spreads over all
cases; tables give the median and the min–max over the repeats. Beside the wall-clock times
(what LAMMPS reports) the tables give CPU-time-normalised ones (wall time × the section's %CPU,
i.e. the time the process was actually on a core): on a shared machine these are the steadier
measure of the code, the wall times are what a user waits.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import platform
import random
import re
import shlex
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from cases import MODELS, SKIN, script  # noqa: E402
from lmp import run_lammps  # noqa: E402
from packing import PACK_DIR, PHI, make_packing, packing_path, read_packing  # noqa: E402
from results import RESULTS, write_section  # noqa: E402
from states import replicated_packing, settled_state  # noqa: E402

ROOT = HERE.parent
RUN_DIR = PACK_DIR / "runs"
RAW_DIR = PACK_DIR / "results"
STEP_BUDGET = 1.0e7          # atom-steps per timed run (~2 s at 0.2 µs per atom-step)
TITLES = {
    "tropdem": "tropdem coarse",
    "granular": "pair granular",
    "hooke": "gran/hooke/history",
    "mixture": "tropdem mixture",
}


def steps_for(natoms: int) -> int:
    s = int(round(STEP_BUDGET / natoms / 50.0)) * 50
    return max(150, min(3000, s))


@dataclass
class Case:
    group: str
    model: str
    natoms: int
    state: Path
    nprocs: int = 1
    neigh: str = "multi"
    repeats: int = 5
    plugin: str | None = None      # plugin build directory (A/B mode)
    label: str = ""
    results: list = field(default_factory=list)

    @property
    def key(self) -> str:
        return f"{self.group}|{self.label or self.model}|{self.natoms}|{self.nprocs}|{self.neigh}"

    def run(self) -> dict:
        steps = steps_for(self.natoms)
        warm = max(20, steps // 10)
        src = script(self.model, str(self.state), steps, warmup=warm, neigh=self.neigh)
        tag = re.sub(r"[^A-Za-z0-9]+", "_", self.key)
        res = run_lammps(src, RUN_DIR, nprocs=self.nprocs, name=f"in.{tag}", plugin_dir=self.plugin)
        r = res.runs[-1]
        n = r["atoms"] * r["steps"]
        out = {
            "pair": r["Pair"] / n * 1e6, "pair_max": r["Pair_max"] / n * 1e6,
            "pair_min": r["Pair_min"] / n * 1e6,
            "whole": r["loop"] / n * 1e6,
            "pair_cpu": r.get("Pair_cpu", float("nan")) / n * 1e6,
            "whole_cpu": r["loop"] * r["cpu_pct"] / 100.0 / n * 1e6,
            "step_ms": r["loop"] / r["steps"] * 1e3,
            "cpu_pct": r["cpu_pct"], "builds": r["builds"], "neighbors": r["neighbors"],
            "rss_kb": res.maxrss_kb, "lmp_mem_mb": r["lmp_mem_mb"], "steps": r["steps"],
            "atoms": r["atoms"], "procs": r["procs"],
        }
        for s in ("Neigh", "Comm", "Modify", "Other", "Output"):
            out[s.lower()] = r[s] / n * 1e6
        self.results.append(out)
        return out


# ------------------------------------------------------------------------------------------
# statistics and formatting

def med(case: Case, key: str) -> float:
    return statistics.median(x[key] for x in case.results)


def rng(case: Case, key: str) -> tuple[float, float]:
    v = [x[key] for x in case.results]
    return min(v), max(v)


def fmt(case: Case | None, key: str, digits: int = 3) -> str:
    if case is None or not case.results:
        return "–"
    lo, hi = rng(case, key)
    return f"{med(case, key):.{digits}f} [{lo:.{digits}f}–{hi:.{digits}f}]"


def ratio(a: Case | None, b: Case | None, key: str) -> float:
    if not a or not b or not a.results or not b.results:
        return float("nan")
    return med(a, key) / med(b, key)


def paired(a: Case, b: Case, key: str) -> tuple[float, float]:
    """min–max over the repeats of a/b, each repeat's a against the same repeat's b."""
    v = [x[key] / y[key] for x, y in zip(a.results, b.results)]
    return (min(v), max(v)) if v else (float("nan"), float("nan"))


def fr(a, b, key) -> str:
    r = ratio(a, b, key)
    if r != r:
        return "–"
    lo, hi = paired(a, b, key)
    return f"{r:.2f} [{lo:.2f}–{hi:.2f}]"


# ------------------------------------------------------------------------------------------
# machine

def sh(cmd: str) -> str:
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True, timeout=30).stdout.strip()
    except Exception:
        return ""


def machine() -> dict:
    cpu = sh("lscpu | grep -E 'Model name|^CPU\\(s\\)|Thread|Core|Socket|L2 cache|L3 cache|MHz'")
    mem = sh("free -g | awk '/Mem:/{print $2\" GiB\"}'")
    gxx = sh("c++ --version | head -1")
    mpich = sh(f"{shlex.quote(str(Path(sys.executable).parent / 'mpichversion'))} | head -1")
    lmpv = sh(f"{shlex.quote(str(Path(sys.executable).parent / 'lmp'))} -h | head -3 | tail -2")
    commit = sh(f"git -C {ROOT} rev-parse --short HEAD")
    dirty = sh(f"git -C {ROOT} status --porcelain -- pair_styles/src | wc -l")
    return {"cpu": cpu, "mem": mem, "gxx": gxx, "mpich": mpich, "lammps": lmpv,
            "commit": commit, "dirty_src_files": dirty, "os": platform.platform(),
            "python": platform.python_version(), "ncores": os.cpu_count()}


def loadavg() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


# ------------------------------------------------------------------------------------------
# states: packings, settled restarts, their contact counts

INFO = """
neighbor {skin!r} multi
comm_modify mode multi vel yes
read_restart {state}
neighbor {skin!r} multi
comm_modify mode multi vel yes
{pair}
{computes}
thermo_style custom step atoms press {cols}
run 0
"""


def state_info(model: str, state: Path) -> dict:
    """Contacts and pressure of a settled state (cached next to it)."""
    cache = state.with_suffix(".info.json")
    if cache.exists():
        return json.loads(cache.read_text())
    from cases import pair_lines
    if model in ("tropdem", "mixture"):
        computes = "compute ph all contact/phases"
        cols = "c_ph[1] c_ph[2] c_ph[3] c_ph[17]"
    else:
        computes = "compute ca all contact/atom\ncompute cs all reduce sum c_ca"
        cols = "c_cs"
    src = INFO.format(skin=SKIN, state=state, pair=pair_lines(model) if model == "granular" else "",
                      computes=computes, cols=cols)
    res = run_lammps(src, RUN_DIR, name=f"in.info_{state.stem}")
    lines = res.output.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:2] == ["Step", "Atoms"])
    vals = [float(v) for v in lines[k + 1].split()]
    info = {"atoms": int(vals[1]), "press": vals[2]}
    if model in ("tropdem", "mixture"):
        info.update(coarse=int(vals[3]), fine=int(vals[4]), gap=int(vals[5]), fine_frac=vals[6],
                    contacts=int(vals[3] + vals[4]))
    else:
        info["contacts"] = int(round(vals[3] / 2))
    cache.write_text(json.dumps(info))
    return info


# ------------------------------------------------------------------------------------------

def build_cases(args) -> tuple[list[Case], dict]:
    sizes = [5100] if args.quick else args.sizes
    R = args.repeats or (3 if args.quick else 5)
    cases: list[Case] = []
    states: dict = {}

    def st(model, data):
        p = settled_state(model, data, log=log)
        states[(model, data.name)] = (p, state_info(model, p))
        return p

    for n in sizes:
        data = make_packing(n, log=log)
        for m in MODELS:
            cases.append(Case("main", m, n, st(m, data), repeats=R))
    if args.ab:
        return cases, states
    # neighbour styles: bin against multi (multi is in "main")
    for n in sizes[:2]:
        data = packing_path(n)
        for m in ("tropdem", "granular", "mixture"):
            cases.append(Case("bin", m, n, st(m, data), neigh="bin", repeats=R if n < 20000 else 3))
    if not args.no_mpi:
        # strong scaling: same packing on 1, 2, 4 ranks (1 rank: the "main" case; --quick: 1, 2)
        strong = [5100] if args.quick else [20000, 80000]
        for n in strong:
            data = packing_path(n)
            for m in ("tropdem", "granular", "mixture"):
                for p in ((2,) if args.quick else (2, 4)):
                    cases.append(Case("strong", m, n, st(m, data), nprocs=p,
                                      repeats=R if n <= 20000 else 3))
        # weak scaling: the 5100 packing replicated 1x, 2x (2 ranks), 4x (4 ranks)
        if not args.quick:
            for rep, p in (((2, 1, 1), 2), ((2, 2, 1), 4)):
                data = replicated_packing(5100, rep)
                for m in ("tropdem", "granular", "mixture"):
                    cases.append(Case("weak", m, 5100 * p, st(m, data), nprocs=p, repeats=3))
    return cases, states


def run_all(cases: list[Case], seed: int = 6) -> None:
    R = max(c.repeats for c in cases)
    total = sum(c.repeats for c in cases)
    done = 0
    t0 = time.time()
    for r in range(R):
        todo = [c for c in cases if r < c.repeats]
        random.Random(seed + r).shuffle(todo)
        for c in todo:
            out = c.run()
            done += 1
            el = time.time() - t0
            log(f"[{done}/{total} {el / 60:.1f} min] {c.key}: pair {out['pair']:.4f} "
                f"whole {out['whole']:.4f} us/atom-step (cpu {out['cpu_pct']:.0f}%)")


def log(msg: str) -> None:
    print(msg, flush=True)


# ------------------------------------------------------------------------------------------
# report

def find(cases, group, model, n, p=1, neigh="multi", label=None):
    for c in cases:
        if (c.group == group and c.model == model and c.natoms == n and c.nprocs == p
                and c.neigh == neigh and (label is None or c.label == label)):
            return c
    return None


def targets_table(cases, sizes) -> list[str]:
    """The speed targets against the measured values (markdown lines)."""
    tgt = []
    for n in sizes:
        t, g = find(cases, "main", "tropdem", n), find(cases, "main", "granular", n)
        tgt.append((f"Pair, tropdem / pair granular, N = {n}", "≤ 0.60", ratio(t, g, "pair"),
                    ratio(t, g, "pair_cpu"), lambda v: v <= 0.60))
        tgt.append((f"whole step, tropdem / pair granular, N = {n}", "≤ 0.75", ratio(t, g, "whole"),
                    ratio(t, g, "whole_cpu"), lambda v: v <= 0.75))
    for n in sorted({c.natoms for c in cases if c.group == "strong"}):
        one = find(cases, "main", "tropdem", n)
        two = find(cases, "strong", "tropdem", n, 2)
        if one and two:
            tgt.append((f"2-rank speedup (whole step), tropdem, N = {n} (median %CPU of the "
                        f"2-rank runs {med(two, 'cpu_pct'):.0f})", "≥ 1.8",
                        ratio(one, two, "step_ms"), float("nan"), lambda v: v >= 1.8))
    if len(sizes) > 1:
        for m in ("tropdem", "mixture"):
            v = [med(find(cases, "main", m, n), "whole") for n in sizes]
            vc = [med(find(cases, "main", m, n), "whole_cpu") for n in sizes]
            tgt.append((f"whole step per atom-step, {TITLES[m]}, max/min over N = "
                        f"{', '.join(map(str, sizes))}", "≤ 1.15 (±15 %)", max(v) / min(v),
                        max(vc) / min(vc), lambda x: x <= 1.15))
    out = ["| target | goal | wall | CPU time | met (wall) |", "|---|---|---|---|---|"]
    for name, goal, val, valc, ok in tgt:
        vc = "–" if valc != valc else f"{valc:.2f}"
        out.append(f"| {name} | {goal} | {val:.2f} | {vc} | {'yes' if ok(val) else '**no**'} |")
    return out


def load_raw(path: Path):
    d = json.loads(Path(path).read_text())
    cases = []
    for c in d["cases"]:
        cs = Case(c["group"], c["model"], c["natoms"], Path(c["state"]), nprocs=c["nprocs"],
                  neigh=c["neigh"], repeats=len(c["results"]))
        cs.results = c["results"]
        cases.append(cs)
    states = {(m, dn): (Path(p), info) for m, dn, p, info in d["states"]}
    return d, cases, states


def report(cases, states, args, mach, t_start, t_end, load0, load1, cmd) -> str:
    sizes = sorted({c.natoms for c in cases if c.group == "main"})
    L = []
    w = L.append
    w("## Pair styles per step, MPI scaling, memory\n")
    w(f"Written by `bench/run_bench.py` on {t_end:%Y-%m-%d %H:%M} UTC, in "
      f"{(t_end - t_start).total_seconds() / 60:.1f} min. Command (from the repository root):\n")
    w(f"```\n{cmd}\n```\n")
    if getattr(args, "from_raw", None):
        again = " ".join(shlex.quote(a) for a in ["python", "bench/run_bench.py"] + sys.argv[1:])
        w(f"This section was written again from that run's raw numbers (`{args.from_raw.name}`, "
          f"kept in `bench/_packings/results/`, git-ignored) with\n\n```\n{again}\n```\n")
    w("### Machine\n")
    w("```")
    w(mach["cpu"])
    w(f"memory {mach['mem']}, {mach['os']}, Python {mach['python']}")
    w(f"compiler {mach['gxx']}; MPI: {mach['mpich']}")
    w(mach["lammps"].replace("\n", " / "))
    w(f"tropdem commit {mach['commit']} ({mach['dirty_src_files']} files of pair_styles/src modified "
      f"in the working tree: the build measured is the installed one)")
    w(f"load average (1/5/15 min) before: {load0}; after: {load1}")
    w("```\n")
    w("The machine has 2 cores and was shared with other engineers running test suites during the "
      "run: wall-clock numbers carry their noise (see the min–max ranges and the %CPU column). "
      "The CPU-time columns (wall time × LAMMPS' %CPU of the section) remove most of it for one "
      "rank. 4 ranks on 2 cores are oversubscribed.\n")

    w("### Set-up\n")
    w(f"- Packings (`bench/packing.py`): periodic cube, solid fraction {PHI}, 8 size classes "
      "(atom types) with diameters log-spaced from 4 to 40 mm and equal solid mass per class "
      "(uniform % finer by mass in log D; number of spheres ∝ D⁻³), random cloud at φ = 0.30 "
      "(`tropdem_packing ... classes 8`, fixed seed), compressed by `fix deform` with the coarse law (μ = 0.4, μ_r = 0.7 during "
      "compaction) and Cundall damping, relaxed at constant volume. Every class has one diameter, "
      "so pair granular's per-type-pair `hooke` stiffness is exactly Eq. 2 for every pair.")
    w("- Each model starts from its own settled state (`bench/states.py`): the packing run "
      "3000 steps with the model and damping, brought to rest, `write_restart` (contact "
      "histories included). A data file loses the frictional histories and the packing "
      "collapses; a settled restart is the quasi-static state a deck runs in.")
    w("- Timed runs: `neighbor 1 mm multi` (skin > D0 = 0.5 mm, as the mixture needs; the same for "
      "every model) with `comm_modify mode multi vel yes`, `neigh_modify every 1 delay 0 check "
      "yes`, `newton on`, `nve/sphere` + `fix damping/cundall 0.7 0.7` (as the decks), Δt = 1 µs, "
      f"{steps_for(5100)} steps for N = 5100 (1e7 atom-steps per run, at least 150), after a "
      "warm-up of a tenth of that.")
    w("- Models: **tropdem coarse** = `pair_style granular/tropdem phase coarse kinematics "
      "granular` (Table 2 coarse set); **pair granular** = `hooke K_n 0 tangential linear_history "
      "K_n 0 0.4 rolling sds K_n 0 0.7` per type pair, K_n from Eq. 2, zero damping (the same "
      "physics: tests/plugin/test_vs_pair_granular.py); **gran/hooke/history** = one K_n (two 4 mm "
      "spheres) for every pair, K_t = K_n, μ = 0.4, no rolling resistance, no damping (the "
      "cheapest history style; its packing is softer for the large spheres, so its state "
      "differs); **tropdem mixture** = `phase registry`, every touching pair of the packing "
      "registered coarse (as the paper registers the contacts of its relaxed packing), other "
      "contacts fine (E = 30 MPa, μ_r = 0.37, F0 = 1.5 N, D0 = 0.5 mm).")
    w("- Times are per atom-step (µs): Pair = LAMMPS' Pair section, whole = loop time; "
      "median [min–max] over the repeats. Ratios: of the medians, [min–max of the "
      "repeat-by-repeat ratios].\n")

    w("#### Settled states\n")
    w("| N | box (mm) | model | p (kPa) | contacts | coarse | fine | attraction-only | fine fraction |")
    w("|---|---|---|---|---|---|---|---|---|")
    for (model, dname), (p, info) in sorted(states.items(), key=lambda kv: (kv[1][1]["atoms"], kv[0][0])):
        n = info["atoms"]
        m = re.search(r"pack_N(\d+)_s\d+(?:_rep(\d+)x(\d+)x(\d+))?", dname)
        base = float(read_packing(packing_path(int(m.group(1))))[3][0]) * 1e3
        rep = [int(g) for g in m.groups()[1:]] if m.group(2) else [1, 1, 1]
        box = " × ".join(f"{base * k:.1f}" for k in rep) if rep != [1, 1, 1] else f"{base:.1f}³"
        w(f"| {n} | {box} | {TITLES[model]} | {info['press'] / 1e3:.0f} | "
          f"{info['contacts']} | {info.get('coarse', '–')} | {info.get('fine', '–')} | "
          f"{info.get('gap', '–')} | {('%.2f' % info['fine_frac']) if 'fine_frac' in info else '–'} |")
    w("")

    w("### Targets\n")
    L.extend(targets_table(cases, sizes))
    w("")

    w("### 1 rank, `neighbor multi`: time per atom-step (µs)\n")
    w("| N | model | Pair | whole step | Pair (CPU time) | whole (CPU time) | Pair / granular | "
      "whole / granular | Pair / hooke | rebuilds | neighbours | %CPU |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in sizes:
        g, h = find(cases, "main", "granular", n), find(cases, "main", "hooke", n)
        for m in MODELS:
            c = find(cases, "main", m, n)
            if not c:
                continue
            w(f"| {n} | {TITLES[m]} | {fmt(c, 'pair')} | {fmt(c, 'whole')} | {fmt(c, 'pair_cpu')} | "
              f"{fmt(c, 'whole_cpu')} | {fr(c, g, 'pair')} | {fr(c, g, 'whole')} | {fr(c, h, 'pair')} | "
              f"{c.results[0]['builds']} | {c.results[0]['neighbors']} | {med(c, 'cpu_pct'):.0f} |")
    w("")
    w("Breakdown of the rest of the step (medians, µs per atom-step):\n")
    w("| N | model | Neigh | Comm | Modify | Other |")
    w("|---|---|---|---|---|---|")
    for n in sizes:
        for m in MODELS:
            c = find(cases, "main", m, n)
            if c:
                w(f"| {n} | {TITLES[m]} | {med(c, 'neigh'):.4f} | {med(c, 'comm'):.4f} | "
                  f"{med(c, 'modify'):.4f} | {med(c, 'other'):.4f} |")
    w("")

    binc = [c for c in cases if c.group == "bin"]
    if binc:
        w("### `neighbor bin` against `neighbor multi` (1 rank)\n")
        w("| N | model | Pair, bin | whole, bin | whole, multi | bin / multi (whole) | neighbours bin / multi |")
        w("|---|---|---|---|---|---|---|")
        for c in binc:
            mc = find(cases, "main", c.model, c.natoms)
            w(f"| {c.natoms} | {TITLES[c.model]} | {fmt(c, 'pair')} | {fmt(c, 'whole')} | "
              f"{fmt(mc, 'whole')} | {fr(c, mc, 'whole')} | {c.results[0]['neighbors']} / "
              f"{mc.results[0]['neighbors'] if mc else '–'} |")
        w("")

    sc = [c for c in cases if c.group == "strong"]
    if sc:
        w("### Strong scaling (same packing on 1, 2, 4 ranks)\n")
        w("Time per step (ms, wall); speedup = 1-rank time / P-rank time (medians); Pair max/avg = "
          "load imbalance of the Pair section over the ranks; neighbours = the sum over the "
          "ranks (with tropdem's newton-off list a pair whose atoms are on two ranks is in both "
          "ranks' lists and computed on both).\n")
        w("| N | model | ranks | time per step (ms) | speedup | efficiency | Pair max/avg | neighbours | %CPU |")
        w("|---|---|---|---|---|---|---|---|---|")
        for n in sorted({c.natoms for c in sc}):
            for m in ("tropdem", "granular", "mixture"):
                one = find(cases, "main", m, n)
                for p in (1, 2, 4):
                    c = one if p == 1 else find(cases, "strong", m, n, p)
                    if not c or not c.results:
                        continue
                    s = ratio(one, c, "step_ms")
                    w(f"| {n} | {TITLES[m]} | {p} | {fmt(c, 'step_ms', 2)} | {s:.2f} | {s / p:.2f} | "
                      f"{med(c, 'pair_max') / med(c, 'pair'):.2f} | {c.results[0]['neighbors']} | "
                      f"{med(c, 'cpu_pct'):.0f} |")
        w("")
    wc = [c for c in cases if c.group == "weak"]
    if wc:
        w("### Weak scaling (5100 spheres per rank: the 5100 packing replicated 1×, 2×, 4×)\n")
        w("| model | ranks | N | time per step (ms) | efficiency t(1)/t(P) | whole per atom-step × ranks (µs) |")
        w("|---|---|---|---|---|---|")
        for m in ("tropdem", "granular", "mixture"):
            one = find(cases, "main", m, 5100)
            for p in (1, 2, 4):
                c = one if p == 1 else find(cases, "weak", m, 5100 * p, p)
                if not c or not c.results:
                    continue
                w(f"| {TITLES[m]} | {p} | {5100 * p} | {fmt(c, 'step_ms', 2)} | "
                  f"{ratio(one, c, 'step_ms'):.2f} | {med(c, 'whole') * p:.3f} |")
        w("")

    w("### Memory (1 rank)\n")
    w("Peak resident set size of the LAMMPS process (GNU time's %M; it includes ~35 MB of "
      "libraries). Per particle: the slope between the two largest N, which removes that "
      "constant part.\n")
    w("| model | " + " | ".join(f"peak RSS N = {n} (MB)" for n in sizes) + " | bytes per particle (slope) |")
    w("|---|" + "---|" * len(sizes) + "---|")
    for m in MODELS:
        cs = [find(cases, "main", m, n) for n in sizes]
        if not all(cs):
            continue
        rss = [max(x["rss_kb"] for x in c.results) for c in cs]
        slope = ((rss[-1] - rss[-2]) * 1024.0 / (sizes[-1] - sizes[-2])) if len(sizes) > 1 else float("nan")
        w(f"| {TITLES[m]} | " + " | ".join(f"{r / 1024:.1f}" for r in rss) +
          f" | {'–' if slope != slope else f'{slope:.0f}'} |")
    w("")

    for extra in getattr(args, "also", None) or []:
        d2, c2, _ = load_raw(extra)
        s2 = sorted({c.natoms for c in c2 if c.group == "main"})
        w(f"### The targets in another full run ({d2['times'][0][:16].replace('T', ' ')} UTC, "
          f"load average before/after {d2['loads'][0]} / {d2['loads'][1]})\n")
        w("Same command, same build of the hot loop, a busier machine: how much the shared "
          "machine moves the numbers, the MPI ones above all.\n")
        L.extend(targets_table(c2, s2))
        w("")

    return "\n".join(L) + "\n"


# ------------------------------------------------------------------------------------------

def ab_main(args) -> None:
    """What a change gained: the tropdem models under several plugin builds, interleaved."""
    builds = [a.split("=", 1) for a in args.ab]
    base, states = build_cases(args)
    cases = []
    for c in base:
        if c.model in ("tropdem", "mixture"):
            for lab, d in builds:
                cases.append(Case("ab", c.model, c.natoms, c.state, repeats=c.repeats,
                                  plugin=str(Path(d).resolve()), label=f"{c.model}:{lab}"))
        elif c.model == "granular":
            cases.append(c)
    t0 = _dt.datetime.utcnow()
    run_all(cases)
    L = [f"# A/B of plugin builds ({t0:%Y-%m-%d %H:%M} UTC)\n",
         "```\n" + " ".join(shlex.quote(a) for a in [sys.executable] + sys.argv) + "\n```\n",
         "| N | case | Pair | whole | Pair (CPU time) | whole (CPU time) | Pair / first build (CPU) | Pair / granular (CPU) |",
         "|---|---|---|---|---|---|---|---|"]
    for n in sorted({c.natoms for c in cases}):
        g = next((c for c in cases if c.model == "granular" and c.natoms == n), None)
        for m in ("tropdem", "mixture"):
            first = None
            for lab, _ in builds:
                c = next(c for c in cases if c.label == f"{m}:{lab}" and c.natoms == n)
                first = first or c
                L.append(f"| {n} | {m} {lab} | {fmt(c, 'pair', 4)} | {fmt(c, 'whole', 4)} | "
                         f"{fmt(c, 'pair_cpu', 4)} | {fmt(c, 'whole_cpu', 4)} | "
                         f"{fr(c, first, 'pair_cpu')} | {fr(c, g, 'pair_cpu')} |")
        if g:
            L.append(f"| {n} | pair granular | {fmt(g, 'pair', 4)} | {fmt(g, 'whole', 4)} | "
                     f"{fmt(g, 'pair_cpu', 4)} | {fmt(g, 'whole_cpu', 4)} | – | 1 |")
    text = "\n".join(L) + "\n"
    RAW_DIR.mkdir(parents=True, exist_ok=True)
    out = RAW_DIR / f"ab_{t0:%Y%m%d_%H%M%S}.md"
    out.write_text(text)
    print(text)
    log(f"written {out}")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="N = 5100 only, 3 repeats")
    ap.add_argument("--repeats", type=int, default=0, help="repeats per case (default 5, quick 3)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[5100, 20000, 80000])
    ap.add_argument("--no-mpi", action="store_true", help="skip the 2- and 4-rank runs")
    ap.add_argument("--ab", nargs="+", metavar="LABEL=DIR",
                    help="compare plugin builds (directories holding tropdemplugin.so)")
    ap.add_argument("--out", type=Path, default=RESULTS,
                    help="the report whose sections are written (default bench/RESULTS.md)")
    ap.add_argument("--from-raw", type=Path, metavar="JSON",
                    help="only write the report from the raw results of an earlier run")
    ap.add_argument("--also", type=Path, nargs="+", metavar="JSON",
                    help="with --from-raw: add the targets table of other runs' raw results")
    ap.add_argument("--decks", action="store_true",
                    help="only the decks' time to solution (its section of the report): the quick "
                         "preset's decks on 1 and 2 ranks (~2 min)")
    ap.add_argument("--decks-paper", action="store_true",
                    help="with --decks: the paper-size decks too (prepare with and without "
                         "target_e, drained at I = 1e-3 and 1e-4, one cyclic cycle) on 1 and 2 "
                         "ranks: many hours")
    ap.add_argument("--decks-raw", type=Path, metavar="JSON",
                    help="with --decks: run nothing, write the decks' section from the raw numbers "
                         "of an earlier --decks run (bench/_packings/decks/decks_<time>.json)")
    ap.add_argument("--no-decks", action="store_true", help="full run without the deck times")
    ap.add_argument("--campaign-logs", type=Path, metavar="DIR",
                    help="with --decks: also tabulate the LAMMPS screen outputs DIR/*.out of a "
                         "paper-size campaign (read only)")
    ap.add_argument("--campaign-note", default="", help="text after the campaign table's title")
    ap.add_argument("--campaign-only", action="store_true",
                    help="with --decks --campaign-logs: run nothing, keep the measured table "
                         "of the decks' section and refresh its campaign part")
    ap.add_argument("--projection", nargs=3, type=Path, metavar=("DRAINED", "PREP_E", "PREP"),
                    help="with --decks: project each figure group from these LAMMPS screen "
                         "outputs (a paper-size drained test, a preparation with target_e, one "
                         "without)")
    args = ap.parse_args(argv)
    if args.decks:
        from deck_times import main_decks
        main_decks(args, log=log)
        return
    RUN_DIR.mkdir(parents=True, exist_ok=True)
    if args.ab:
        ab_main(args)
        return
    if args.from_raw:
        d, cases, states = load_raw(args.from_raw)
        t = [_dt.datetime.fromisoformat(x) for x in d["times"]]
        text = report(cases, states, args, d["machine"], t[0], t[1], d["loads"][0], d["loads"][1],
                      d["cmd"])
        write_section("bench", text, args.out)
        log(f"written the bench section of {args.out} from {args.from_raw}")
        return
    cmd = " ".join(shlex.quote(a) for a in ["python", "bench/run_bench.py"] + sys.argv[1:])
    t_start = _dt.datetime.utcnow()
    load0 = loadavg()
    mach = machine()
    cases, states = build_cases(args)
    log(f"{len(cases)} cases, {sum(c.repeats for c in cases)} runs")
    run_all(cases)
    if not args.no_decks:
        from deck_times import main_decks
        args.decks_paper = args.decks_paper and not args.quick
        main_decks(args, log=log)
    t_end = _dt.datetime.utcnow()
    load1 = loadavg()
    RAW_DIR.mkdir(parents=True, exist_ok=True)
    raw = RAW_DIR / f"bench_{t_start:%Y%m%d_%H%M%S}.json"
    raw.write_text(json.dumps({
        "machine": mach, "cmd": cmd, "times": [t_start.isoformat(), t_end.isoformat()],
        "loads": [load0, load1],
        "states": [[m, dn, str(p), info] for (m, dn), (p, info) in states.items()],
        "cases": [
        {"key": c.key, "model": c.model, "natoms": c.natoms, "nprocs": c.nprocs, "neigh": c.neigh,
         "group": c.group, "state": str(c.state), "results": c.results} for c in cases]}, indent=1))
    text = report(cases, states, args, mach, t_start, t_end, load0, load1, cmd)
    write_section("bench", text, args.out)
    log(f"written the bench section of {args.out} (raw numbers: {raw})")


if __name__ == "__main__":
    main()
