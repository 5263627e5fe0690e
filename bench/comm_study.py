#!/usr/bin/env python3
"""2-rank efficiency of the drained deck at paper size: settings of communication, processor
grid, newton and load balance, measured in the deck itself.

    .venv/bin/python bench/comm_study.py [--sizes 5100 20000] [--steps 3000] [--repeats 3]
        [--cases 0 1 3]     # only these cases (indices into CASES; 0, the 1-rank run, first)
    .venv/bin/python bench/comm_study.py --report   # the report's section from the raw files

Each case runs `decks/triaxial_drained.in -var preset paper` (mixture, walls, I = 1e-4) on the
same prepared sample for about --steps steps (a short `ea_max`; one thermo row and one frame, as
a paper-length test writes one every ~1350 steps), from a copy of decks/ with the case's
settings patched in (bench/_packings/comm/decks_<case>/). The samples are prepared first if
missing (decks/prepare.in, N = 5100: a few minutes; N = 20 000: about half an hour on a busy
machine). Runs are interleaved: each repeat runs every case once, in a shuffled order, and the
tables give ratios to the 1-rank run of the same repeat (median over the repeats), so a busy
period of the shared machine falls on all cases alike. Rank independence: the deck's end state
(summary.json: q, p, ε_v, contact counts) against the 1-rank run.

Writes the section "comm" of bench/RESULTS.md (bench/results.py) and the raw numbers to
bench/_packings/comm/comm_<time>.json (git-ignored). The section has a table per size of each
study run: those found in the raw files, and those of the section as last written whose raw
files are not here. Notes on them: docs/performance.md.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import os
import random
import re
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from lmp import run_lammps  # noqa: E402
from results import RESULTS, section, write_section  # noqa: E402

WORK = HERE / "_packings" / "comm"
DECKS = ROOT / "decks"
# the paper preset at N (the number of overlapping pairs in proportion: 1500 for 5100)
SAMPLE_VARS = {5100: {}, 20000: {"N": 20000, "overlaps": 5900}}

# label, ranks, lines before read_restart, replacement of the comm_modify line, lines after
# the system settings
BASE_COMM = "comm_modify mode multi vel yes"
CASES = [
    ("1 rank (decks)", 1, "", BASE_COMM, ""),
    ("2 ranks (decks: multi, newton on, grid auto)", 2, "", BASE_COMM, ""),
    ("2 ranks, comm_modify mode single", 2, "", "comm_modify mode single vel yes", ""),
    ("2 ranks, newton off", 2, "newton off", BASE_COMM, ""),
    ("2 ranks, processors 2 1 1", 2, "processors 2 1 1", BASE_COMM, ""),
    ("2 ranks, processors 1 1 2", 2, "processors 1 1 2", BASE_COMM, ""),
    ("2 ranks, balance shift", 2, "", BASE_COMM, "balance 1.0 shift xyz 20 1.01"),
    ("2 ranks, newton off + balance", 2, "newton off", BASE_COMM, "balance 1.0 shift xyz 20 1.01"),
    # MPICH: a rank that polled once without progress sleeps (docs/performance.md, "Oversubscription")
    ("2 ranks, MPICH throttle", 2, "", BASE_COMM, ""),
]
ENV = {"2 ranks, MPICH throttle": {"MPIR_CVAR_CH4_PROGRESS_THROTTLE": "1",
                                   "MPIR_CVAR_CH4_PROGRESS_THROTTLE_NO_PROGRESS_COUNT": "1"}}


def slug(label: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in label).strip("_")[:40]


def patched_decks(label: str, before: str, comm: str, after: str) -> Path:
    """A copy of decks/ with the case's settings (checked: each patch must apply)."""
    d = WORK / f"decks_{slug(label)}"
    if d.exists():
        shutil.rmtree(d)
    shutil.copytree(DECKS, d)
    load = d / "common" / "lab_load.in"
    t = load.read_text()
    anchor = "units si\natom_style sphere\n"
    assert anchor in t, "lab_load.in changed: no 'units si / atom_style sphere'"
    load.write_text(t.replace(anchor, (before + "\n" if before else "") + anchor, 1))
    system = d / "common" / "system.in"
    t = system.read_text()
    assert BASE_COMM in t, "system.in changed: no comm_modify line"
    t = t.replace(BASE_COMM, comm, 1) + "\ntimer full\n" + (after + "\n" if after else "")
    system.write_text(t)
    return d


def deck_vars(n: int) -> dict:
    return dict({"preset": "paper", "runs": str(WORK / f"runs{n}")}, **SAMPLE_VARS[n])


def prepare(n: int) -> None:
    """The paper-preset sample at N = n (decks/prepare.in; nothing to do if it exists)."""
    v = deck_vars(n)
    args = ["-in", str(DECKS / "prepare.in"), "-var", "deckdir", str(DECKS), "-nocite",
            "-log", "none"]
    for k, x in v.items():
        args += ["-var", k, str(x)]
    print(f"preparing (or finding) the N = {n} sample", flush=True)
    WORK.mkdir(parents=True, exist_ok=True)
    with open(WORK / f"prepare{n}.out", "w") as out:
        subprocess.run([str(Path(sys.executable).parent / "lmp")] + args, cwd=WORK, check=True,
                       stdout=out, stderr=subprocess.STDOUT)


def run_case(n: int, case, ea_max: float, decks: Path) -> dict:
    label, ranks, *_ = case
    name = f"c{n}_{slug(label)}"
    v = dict(deck_vars(n), deckdir=str(decks), name=name, overwrite="yes", ea_max=ea_max,
             nthermo=1, nframes=1, ckpt_every=10 ** 9)
    saved = {k: os.environ.get(k) for k in ENV.get(label, {})}
    os.environ.update(ENV.get(label, {}))
    try:
        res = run_lammps(f"include {decks}/triaxial_drained.in\n", WORK, nprocs=ranks,
                         name=f"in.{name}", variables=v, timeout=7200)
    finally:
        for k, x in saved.items():
            if x is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = x
    r = max(res.runs, key=lambda x: x["steps"])
    summ = json.loads((WORK / f"runs{n}" / name / "summary.json").read_text())
    out = {k: r.get(k, float("nan")) for k in ("loop", "steps", "atoms", "procs", "cpu_pct",
                                               "Pair", "Comm", "Modify", "Neigh", "Output",
                                               "Other", "builds")}
    for key in ("Nlocal", "Nghost"):
        out[key] = nghost(res.output, key)
    out["grid"] = grid(res.output)
    out["end"] = {k: summ[k] for k in ("q", "p", "ev", "contacts_coarse", "contacts_fine")}
    return out


def nghost(text: str, key: str) -> float:
    m = re.findall(rf"^{key}:\s+([\d.e+]+) ave\s+([\d.e+]+) max", text, re.M)
    return float(m[-1][1]) if m else float("nan")


def grid(text: str) -> str:
    m = re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", text)
    return "x".join(m[-1]) if m else "?"


def loadavg() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[5100, 20000])
    ap.add_argument("--steps", type=int, default=3000, help="about this many steps per run")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cases", type=int, nargs="+", help="only these cases (indices into CASES)")
    ap.add_argument("--report", action="store_true",
                    help="only write the report's section from the raw files of earlier runs")
    args = ap.parse_args(argv)
    if args.report:
        report()
        return
    cases = [CASES[k] for k in (args.cases or range(len(CASES)))]
    assert cases[0][1] == 1, "case 0 (1 rank) is the baseline"
    for n in args.sizes:
        prepare(n)
    decks = {c[0]: patched_decks(c[0], c[2], c[3], c[4]) for c in cases}
    # dt = 0.4 r_min sqrt(8 rho / 3E) = 3.536e-6 s, rate = I / (d50 sqrt(rho/p0)) = 0.048 /s
    ea_max = args.steps * 3.536e-6 * 0.0481
    t0, load0 = _dt.datetime.utcnow(), loadavg()
    rows = {(n, c[0]): [] for n in args.sizes for c in cases}
    for rep in range(args.repeats):
        for n in args.sizes:
            order = list(cases)
            random.Random(11 + rep).shuffle(order)
            for c in order:
                r = run_case(n, c, ea_max, decks[c[0]])
                rows[(n, c[0])].append(r)
                print(f"[{rep}] N={n} {c[0]}: loop {r['loop']:.2f} s, Pair {r['Pair']:.2f} "
                      f"Comm {r['Comm']:.2f} Modify {r['Modify']:.2f} (load {loadavg()})",
                      flush=True)
    t1, load1 = _dt.datetime.utcnow(), loadavg()
    WORK.mkdir(parents=True, exist_ok=True)
    raw = WORK / f"comm_{t0:%Y%m%d_%H%M%S}.json"
    raw.write_text(json.dumps({"t": [t0.isoformat(), t1.isoformat()], "load": [load0, load1],
                               "rows": [[n, lab, rs] for (n, lab), rs in rows.items()]}, indent=1))
    raw_d = json.loads(raw.read_text())
    raw_d.update(commit=subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT,
                                       capture_output=True, text=True).stdout.strip(),
                 steps=args.steps, repeats=args.repeats, sizes=args.sizes,
                 cases=[c[0] for c in cases])
    raw.write_text(json.dumps(raw_d, indent=1))
    report()


TITLE = re.compile(r"^\*\*N = (\d+)\*\* \(.*?(\d{4}-\d\d-\d\d \d\d:\d\d)", re.M)


def table_blocks(text: str | None) -> dict[str, str]:
    """The tables of a section as written ("**N = ..." title line -> the title and its table)."""
    if not text:
        return {}
    starts = [m.start() for m in TITLE.finditer(text)] + [len(text)]
    out = {}
    for a, b in zip(starts, starts[1:]):
        block = text[a:b].split("\n\n|", 1)
        body = block[0] + ("\n\n|" + block[1].split("\n\n", 1)[0] if len(block) > 1 else "")
        out[body.split("\n", 1)[0]] = body.rstrip() + "\n"
    return out


def report() -> None:
    """The section "comm": a table for each size of each study run (raw files in
    bench/_packings/comm/; the tables of the section as last written are kept where their raw
    files are missing)."""
    studies = []
    for f in sorted(WORK.glob("comm_*.json")):
        d = json.loads(f.read_text())
        if "commit" in d:
            studies += [(n, d) for n in d["sizes"]]
    L = ["## Two ranks at paper size\n",
         "Written by `bench/comm_study.py` (below: its options, date, commit and load average "
         "for each size). The drained deck (`decks/triaxial_drained.in -var preset paper`: "
         "mixture, walls, I = 1e-4, dtfactor 0.4) for the given number of steps on the "
         "paper-preset sample of N spheres, each case a copy of decks/ with one setting "
         "changed, interleaved repeats. Loop time: median over the repeats (s); speedup: the "
         "1-rank loop time of the same repeat over this one (median); %CPU: LAMMPS' CPU use of "
         "the run (per rank; below 100 %: the rank waited for a core); sections: median "
         "seconds (average over the ranks); Nghost: max over the ranks; end: the deck's end "
         "state (summary.json) against the 1-rank run of the first repeat: relative "
         "differences of q and p, difference of ε_v, change of the coarse + fine contact "
         "counts.\n"]
    blocks = table_blocks(section("comm", RESULTS))
    for n, d in studies:
        T = []
        rows = {(m, lab): rs for m, lab, rs in d["rows"]}
        cases = d["cases"]
        base = rows[(n, cases[0])]
        T += [f"**N = {n}** (`--steps {d['steps']} --repeats {d['repeats']}`, "
              f"{d['t'][0][:16].replace('T', ' ')}–{d['t'][1][11:16]} UTC, commit {d['commit']}, "
              f"load average {d['load'][0]} before, {d['load'][1]} after)\n",
              "| case | grid | loop (s) | speedup | %CPU | Pair | Comm | Modify | Neigh | "
              "Nghost max | end: rel. Δq | end: rel. Δp | end: Δε_v | end: Δ contacts |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for lab in cases:
            rs = rows[(n, lab)]
            sp = statistics.median(b["loop"] / r["loop"] for b, r in zip(base, rs))
            med = {k: statistics.median(r[k] for r in rs)
                   for k in ("loop", "cpu_pct", "Pair", "Comm", "Modify", "Neigh")}
            e0, e = base[0]["end"], rs[0]["end"]
            dq, dp = (abs(e[k] - e0[k]) / abs(e0[k]) for k in ("q", "p"))
            dv = e["ev"] - e0["ev"]
            dc = (e["contacts_coarse"] + e["contacts_fine"]
                  - e0["contacts_coarse"] - e0["contacts_fine"])
            T.append(f"| {lab} | {rs[0]['grid']} | {med['loop']:.2f} | {sp:.2f} | "
                     f"{med['cpu_pct']:.0f} | {med['Pair']:.2f} | {med['Comm']:.2f} | "
                     f"{med['Modify']:.2f} | {med['Neigh']:.2f} | {rs[0]['Nghost']:.0f} | "
                     f"{dq:.1e} | {dp:.1e} | {dv:+.1e} | {dc:+.0f} |")
        blocks[T[0].rstrip("\n")] = "\n".join(T) + "\n"
    if not blocks:
        print("no raw numbers and no section: nothing to write")
        return

    def order(title: str):
        m = TITLE.match(title)
        return (int(m.group(1)), m.group(2)) if m else (0, title)
    L += [blocks[t] for t in sorted(blocks, key=order)]
    L.append("Notes on these tables (hand-written): [docs/performance.md](../docs/performance.md"
             "#two-ranks-at-paper-size-notes).\n")
    text = "\n".join(L) + "\n"
    write_section("comm", text, RESULTS)
    print(text)


if __name__ == "__main__":
    main()
