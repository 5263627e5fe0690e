"""What a preparation trial costs and what its settings change (issue 23 item 2): the
preparation's time step (``dtfactor_prep``), the wall servo's speed cap (``servo_vmax``) and
the equilibrium tolerance (``ufr_tol``), each changed alone from the paper preset, on one
plain preparation (no search: one trial) of the workflow's mixture cloud at a fixed
compaction friction. Each row: CPU and wall time, and the sample's e, fine share, Z_m per
phase and A, beside the spread of the same quantities over seeds (``--scatter``: the .json of
samples that differ only by seed), the yardstick for changing a default.

    .venv/bin/python bench/prep_costs.py [--jobs 2] [--scatter 'runs/.../mix_e071*.json']

Writes the section ``prepcost`` of bench/RESULTS.md and ``<work>/prep_costs.json``.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import glob
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import results  # noqa: E402
from prep_run import git, loadavg, machine, run_prepare  # noqa: E402

# the workflow's mixture cloud (2000 pairs, fraction 0.35, seed 12345) at mu_comp 0.23, which
# gives e ~ 0.71 (validation/skeleton.md), paper preset, walls, 100 kPa
BASE = {"preset": "paper", "overlaps": 2000, "seed": 12345, "mu_comp": 0.23}
CASES = {
    "base": ("paper preset (dtfactor_prep 0.2, servo_vmax 0.1 m/s, ufr_tol 1e-3)", {}),
    "dt04": ("dtfactor_prep 0.4", {"dtfactor_prep": 0.4}),
    "dt05": ("dtfactor_prep 0.5", {"dtfactor_prep": 0.5}),
    "vmax02": ("servo_vmax 0.2 m/s", {"servo_vmax": 0.2}),
    "vmax005": ("servo_vmax 0.05 m/s", {"servo_vmax": 0.05}),
    "ufr2e3": ("ufr_tol 2e-3", {"ufr_tol": 2e-3}),
}
# the columns of the state: (summary key, header, scale, format)
STATE = [("e", "e", 1, ".3f"), ("fine_fraction", "fine share (%)", 100, ".1f"),
         ("Zm_coarse", "Z_m coarse", 1, ".2f"), ("Zm_fine", "Z_m fine", 1, ".2f"),
         ("A", "A", 1, ".3f")]


def spread(summaries: list[dict]) -> list[str]:
    """The range (max - min) over seeds of each STATE column."""
    out = []
    for key, _, scale, fmt in STATE:
        v = [scale * s[key] for s in summaries if key in s]
        out.append(f"{max(v) - min(v):{fmt}}" if len(v) > 1 else "–")
    return out


def render(raw: dict) -> str:
    rows = raw["rows"]
    base = next((r for r in rows if r["name"] == "base" and r["status"] == 0), None)
    L = ["## What a preparation trial costs (issue 23 item 2)", "",
         f"Measured {raw['date']} on {raw['machine']} at {raw['commit']}, {raw['jobs']} "
         f"preparations at a time on the 2 cores, load average {raw['load0']} before, "
         f"{raw['load1']} after. One plain preparation each (generation, relaxation, one "
         "compaction, hold, save) of the workflow's mixture cloud: paper preset, N = 5100, "
         "2000 overlapping pairs, fraction 0.35, seed 12345, μ_comp 0.23, walls, 100 kPa; one "
         "setting changed per row. CPU: the process's user + system time.", "",
         "| setting | " + " | ".join(h for _, h, _, _ in STATE) + " | CPU (min) | wall (min) | "
         "CPU / paper preset |", "|---" * (len(STATE) + 4) + "|"]
    for r in rows:
        s = r.get("summary", {})
        cells = [f"{scale * s[k]:{fmt}}" if k in s else "–" for k, _, scale, fmt in STATE]
        ratio = f"{r['cpu'] / base['cpu']:.2f}" if base and r["status"] == 0 else "–"
        label = r["label"] if r["status"] == 0 else f"{r['label']} (failed: {r['status']})"
        L.append(f"| {label} | " + " | ".join(cells) +
                 f" | {r['cpu'] / 60:.1f} | {r['wall'] / 60:.1f} | {ratio} |")
    if raw.get("scatter"):
        L.append("| *range over seeds* (" + ", ".join(raw["scatter_names"]) + ") | " +
                 " | ".join(spread(raw["scatter"])) + " | | | |")
    L.append("")
    return "\n".join(L)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--work", default=str(ROOT / "runs_bench" / "prep_costs"))
    ap.add_argument("--scatter", default="", help="glob of sample .json that differ only by seed")
    ap.add_argument("--raw", help="rewrite the section from this raw .json")
    ap.add_argument("--results", default=str(results.RESULTS))
    a = ap.parse_args(argv)
    if a.raw:
        raw = json.loads(Path(a.raw).read_text())
    else:
        names = [n for n in a.cases.split(",") if n]
        unknown = [n for n in names if n not in CASES]
        if unknown:
            raise SystemExit(f"ERROR: --cases: unknown {', '.join(unknown)} (known: {', '.join(CASES)})")
        work = Path(a.work)
        load0 = loadavg()
        with ThreadPoolExecutor(a.jobs) as ex:
            rows = list(ex.map(lambda n: dict(run_prepare(ROOT / "decks", work / n,
                                                          dict(BASE, **CASES[n][1])),
                                              name=n, label=CASES[n][0]), names))
        files = sorted(glob.glob(a.scatter)) if a.scatter else []
        raw = {"date": f"{_dt.datetime.utcnow():%Y-%m-%d %H:%M} UTC",
               "commit": git("rev-parse", "--short", "HEAD"), "jobs": a.jobs, "machine": machine(),
               "load0": load0, "load1": loadavg(), "rows": rows,
               "scatter": [json.loads(Path(f).read_text()) for f in files],
               "scatter_names": [Path(f).stem for f in files]}
        work.mkdir(parents=True, exist_ok=True)
        (work / "prep_costs.json").write_text(json.dumps(raw, indent=1))
    results.write_section("prepcost", render(raw), Path(a.results))
    print(render(raw))


if __name__ == "__main__":
    main()
