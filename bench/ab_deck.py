#!/usr/bin/env python3
"""A/B of two plugin builds on a deck: the same deck run with each build, interleaved, the
outputs compared byte for byte and LAMMPS' timing breakdown side by side.

    .venv/bin/python bench/ab_deck.py --builds old=DIR new=DIR --runs RUNS [--ea-max 5e-4]
        [--repeats 3] [--ranks 1] [-- -var name value ...]

DIR holds a tropdemplugin.so; RUNS is the decks' ${runs} folder holding the prepared paper
sample (e.g. the one bench/comm_study.py prepares). Each run is `decks/triaxial_drained.in
-var preset paper -var ea_max EA` (one thermo row and one frame at the end, as in
bench/comm_study.py). Prints a markdown table; identical = thermo.txt, summary.json and the
last particle and contact dumps of the run equal to those of the first build, byte for byte;
CPU time = loop time x LAMMPS' %CPU (the steadier measure on a shared machine).
"""
from __future__ import annotations

import argparse
import random
import statistics
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from lmp import run_lammps  # noqa: E402

WORK = HERE / "_packings" / "ab_deck"


def outputs(rundir: Path) -> dict:
    files = {"thermo.txt": rundir / "thermo.txt", "summary.json": rundir / "summary.json"}
    for pat in ("particles.*.dump", "contacts.*.dump"):
        last = sorted(rundir.glob(pat), key=lambda p: int(p.name.split(".")[1]))
        if last:
            files[pat] = last[-1]
    out = {}
    for k, p in files.items():
        b = p.read_bytes()
        if k == "summary.json":    # the sample path and run name differ between the builds
            import json
            d = json.loads(b)
            d.pop("run", None)
            b = json.dumps(d, sort_keys=True).encode()
        out[k] = b
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--builds", nargs="+", required=True, metavar="LABEL=DIR")
    ap.add_argument("--runs", type=Path, required=True)
    ap.add_argument("--ea-max", type=float, default=5e-4)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("extra", nargs="*", help="more deck variables: name value ...")
    args = ap.parse_args(argv)
    builds = [b.split("=", 1) for b in args.builds]
    extra = dict(zip(args.extra[::2], args.extra[1::2]))
    rows = {lab: [] for lab, _ in builds}
    outs = {}
    for rep in range(args.repeats):
        order = list(builds)
        random.Random(rep).shuffle(order)
        for lab, d in order:
            name = f"ab_{lab}"
            v = dict({"deckdir": str(ROOT / "decks"), "preset": "paper",
                      "runs": str(args.runs.resolve()), "name": name, "overwrite": "yes",
                      "ea_max": args.ea_max, "nthermo": 1, "nframes": 1, "ckpt_every": 10 ** 9},
                     **extra)
            res = run_lammps(f"include {ROOT}/decks/triaxial_drained.in\n", WORK,
                             nprocs=args.ranks, name=f"in.{name}", variables=v,
                             plugin_dir=str(Path(d).resolve()), timeout=7200)
            r = max(res.runs, key=lambda x: x["steps"])
            rows[lab].append(r)
            outs[lab] = outputs(args.runs / name)
            print(f"[{rep}] {lab}: loop {r['loop']:.2f} s ({r['cpu_pct']:.0f} % CPU) Pair "
                  f"{r['Pair']:.2f} Modify {r['Modify']:.2f}", flush=True)
    first = builds[0][0]
    print(f"\n| build | steps | loop (s) | loop / {first} (per repeat, median) | CPU time (s) | "
          f"CPU time / {first} (per repeat, median) | Pair | Modify | Neigh | Comm | Output | "
          "identical outputs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for lab, _ in builds:
        rs = rows[lab]
        ratio = statistics.median(r["loop"] / b["loop"] for r, b in zip(rs, rows[first]))
        cpu = [r["loop"] * r["cpu_pct"] / 100.0 for r in rs]
        cpu0 = [r["loop"] * r["cpu_pct"] / 100.0 for r in rows[first]]
        cratio = statistics.median(a / b for a, b in zip(cpu, cpu0))
        same = all(outs[lab][k] == outs[first][k] for k in outs[first])
        med = {k: statistics.median(r[k] for r in rs)
               for k in ("loop", "Pair", "Modify", "Neigh", "Comm", "Output")}
        print(f"| {lab} | {rs[0]['steps']} | {med['loop']:.2f} | {ratio:.3f} | "
              f"{statistics.median(cpu):.2f} | {cratio:.3f} | {med['Pair']:.2f} | "
              f"{med['Modify']:.2f} | {med['Neigh']:.2f} | {med['Comm']:.2f} | "
              f"{med['Output']:.2f} | {'yes' if same else 'NO: ' + ', '.join(k for k in outs[first] if outs[lab][k] != outs[first][k])} |")


if __name__ == "__main__":
    main()
