"""The preparation's calibration searches at paper size, today's decks against an earlier
commit's (issue 23 item 1): for each target, the trials, the final e and fine share, the CPU
and wall time of the whole preparation (generation, relaxation, every trial, the save), both
searches on the same seed with the same plugin build (the installed one: the earlier decks
are extracted with ``git archive`` and run with ``-var deckdir``).

    .venv/bin/python bench/prep_search.py [--before REV] [--jobs 2] [--cases e071,...]
    .venv/bin/python bench/prep_search.py --raw runs_bench/prep_search.json   # rewrite the section

Writes the section ``prep`` of bench/RESULTS.md (bench/results.py) and the raw numbers to
``<work>/prep_search.json``. CPU time: the child's user + system time (``os.wait4``), the
measure that holds when two preparations share the machine's two cores; wall time beside it.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import json
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import results  # noqa: E402
from prep_run import extract_decks, git, loadavg, machine, run_prepare  # noqa: E402

# the workflow's mixture cloud (workflow/config.yaml mix_e071: 2000 pairs, the preset's
# fraction 0.35, seed 12345), paper preset, 100 kPa
BASE = {"preset": "paper", "overlaps": 2000, "seed": 12345}
# name -> (label, decks: before | now, variables)
CASES = {
    "e062_before": ("target_e 0.62", "before", {"target_e": 0.62}),
    "e062_now": ("target_e 0.62", "now", {"target_e": 0.62}),
    "e071_before": ("target_e 0.71", "before", {"target_e": 0.71}),
    "e071_now": ("target_e 0.71", "now", {"target_e": 0.71}),
    "e071_now_guess": ("target_e 0.71, mu_comp 0.23", "now", {"target_e": 0.71, "mu_comp": 0.23}),
    "e082_before": ("target_e 0.82", "before", {"target_e": 0.82}),
    "e082_now": ("target_e 0.82", "now", {"target_e": 0.82}),
    "fine071_now": ("target_fine 0.71 (fraction) + target_e 0.71, mu_comp 0.23", "now",
                    {"target_fine": 0.71, "target_e": 0.71, "mu_comp": 0.23}),
}


def mu_path(r: dict) -> str:
    """'0.4 → 0.855, 0.22 → 0.705' from the mu_search.txt lines."""
    steps = []
    for ln in r["mu_trials"]:
        w = ln.split()
        steps.append(f"{float(w[w.index('mu_comp') + 1]):.3g} → {float(w[w.index('e') + 2]):.3f}")
    return ", ".join(steps)


def render(raw: dict) -> str:
    rows = {r["name"]: r for r in raw["rows"]}
    L = ["## The preparation's calibration searches (issue 23 item 1)", "",
         f"Measured {raw['date']} on {raw['machine']} at {raw['commit']} (the decks before: "
         f"{raw['before']}; the same plugin build for both), {raw['jobs']} preparations at a "
         f"time on the 2 cores, load average {raw['load0']} before, {raw['load1']} after. "
         + ("Paper preset, N = 5100, 2000 overlapping pairs, fraction 0.35, seed 12345, walls, "
            "100 kPa, `e_tol` 0.01." if raw.get("preset", "paper") == "paper" else
            "**Quick preset (a check of the script, not a measure)**.") + " CPU time: the process's user + system time; wall beside it.",
         "", "| target | decks | trials (μ_comp → e) | final e | fine share | CPU (min) | "
         "wall (min) | CPU / before |", "|---|---|---|---|---|---|---|---|"]
    for name, r in rows.items():
        before = rows.get(name.split("_")[0] + "_before")
        ratio = f"{r['cpu'] / before['cpu']:.2f}" if before and before is not r and r["status"] == 0 \
            and before["status"] == 0 else "–"
        fine = ""
        if r["fine_trials"]:
            fine = " (fine: " + ", ".join(
                f"{float(w[w.index('fraction') + 1]):.4g} → {float(w[w.index('share') + 1]):.3f}"
                for w in (ln.split() for ln in r["fine_trials"]) if "share" in w) + ")"
        e = f"{r['e']:.3f}" if r["e"] is not None else f"failed ({r['status']})"
        fs = f"{100 * r['fine']:.1f} %" if r["fine"] is not None else "–"
        L.append(f"| {r['label']} | {'before' if name.endswith('_before') else 'now'} | "
                 f"{len(r['mu_trials'])}: {mu_path(r)}{fine} | {e} | {fs} | {r['cpu'] / 60:.1f} | "
                 f"{r['wall'] / 60:.1f} | {ratio} |")
    L += ["", "Now: the first trial at `mu_comp` (default 0.4), the second the Newton step with "
          "de/dμ_comp = 0.8 (`tropdem_search ... dfdx`), then regula falsi; before: the first "
          "at `mu_c` 0.4, the second at half of it. With both targets the e search's first "
          "trial is the fine search's last state.", ""]
    return "\n".join(L)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--before", default="61cd28b", help="the commit whose decks are 'before'")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--work", default=str(ROOT / "runs_bench" / "prep_search"))
    ap.add_argument("--raw", help="rewrite the section from this raw .json")
    ap.add_argument("--quick", action="store_true",
                    help="quick preset, its own overlaps (a check of the script, not a measure)")
    ap.add_argument("--results", default=str(results.RESULTS))
    a = ap.parse_args(argv)
    if a.raw:
        raw = json.loads(Path(a.raw).read_text())
    else:
        work = Path(a.work)
        work.mkdir(parents=True, exist_ok=True)
        decks = {"before": extract_decks(a.before, work), "now": ROOT / "decks"}
        names = [n for n in a.cases.split(",") if n]
        unknown = [n for n in names if n not in CASES]
        if unknown:
            raise SystemExit(f"ERROR: --cases: unknown {', '.join(unknown)} (known: {', '.join(CASES)})")
        load0 = loadavg()
        with ThreadPoolExecutor(a.jobs) as ex:
            base = {"preset": "quick", "seed": 12345} if a.quick else BASE
            rows = list(ex.map(lambda n: dict(run_prepare(decks[CASES[n][1]], work / n,
                                                          dict(base, **CASES[n][2])),
                                              name=n, label=CASES[n][0]), names))
        raw = {"date": f"{_dt.datetime.utcnow():%Y-%m-%d %H:%M} UTC", "commit": git("rev-parse", "--short", "HEAD"),
               "before": a.before, "jobs": a.jobs, "preset": "quick" if a.quick else "paper", "machine": machine(), "load0": load0,
               "load1": loadavg(), "rows": rows}
        (work / "prep_search.json").write_text(json.dumps(raw, indent=1))
    results.write_section("prep", render(raw), Path(a.results))
    print(render(raw))


if __name__ == "__main__":
    main()
