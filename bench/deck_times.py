"""Time to solution of the decks (bench/run_bench.py --decks): the decks themselves, run as a
user runs them, on 1 and 2 ranks; the paper-size runs of a campaign read from its logs; the
projection for each figure group of the paper (workflow/config.yaml).

Writes the section "decks" of bench/RESULTS.md (bench/results.py; the notes on these numbers
are in docs/performance.md).
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
DECKS = ROOT / "decks"
WORK = HERE / "_packings" / "decks"
CONFIG = ROOT / "workflow" / "config.yaml"
# the newest paper-size deck times (written by --decks --decks-paper, kept by the other runs)
PAPER_RAW = HERE / "decks_paper.json"

from lmp import run_lammps  # noqa: E402
from prep_run import git, loadavg  # noqa: E402
from results import RESULTS, section, write_section  # noqa: E402
from tropdem_post.lammps_log import parse_log  # noqa: E402

# (label, deck, variables); the lab decks use the sample the first entry prepares
QUICK = [
    ("prepare", "prepare.in", {"overwrite": "yes"}),
    ("triaxial_drained", "triaxial_drained.in", {}),
    ("triaxial_undrained", "triaxial_undrained.in", {}),
    ("cyclic", "cyclic.in", {}),
    ("oedometer", "oedometer.in", {}),
]
PAPER = [
    ("prepare", "prepare.in", {"overwrite": "yes"}),
    ("prepare, target_e 0.71", "prepare.in", {"overwrite": "yes", "target_e": 0.71}),
    ("drained to 20 %, I = 1e-3", "triaxial_drained.in", {"inertial": 1e-3}),
    ("drained to 20 %, I = 1e-4", "triaxial_drained.in", {}),
    ("cyclic, 1 cycle at 0.2 %", "cyclic.in", {"cycles": 1, "amplitude": 0.002}),
]

# paper preset (decks/common/defaults.in, preset_paper.in): dt = dtfactor r_min sqrt(8 rho/3E)
RHO, EMAX, RMIN, D50 = 2710.0, 370e6, 2e-3, 0.01264     # d50 of the loguniform 4-40 mm grading
DT_LAB = 0.4 * RMIN * math.sqrt(8 * RHO / (3 * EMAX))


def commit() -> str:
    return git("rev-parse", "--short", "HEAD")


def run_deck(preset: str, ranks: int, label: str, deck: str, extra: dict) -> dict:
    runs = WORK / f"{preset}_np{ranks}"
    name = re.sub(r"[^A-Za-z0-9]+", "_", label).strip("_")
    v = dict({"deckdir": str(DECKS), "preset": preset, "runs": str(runs)}, **extra)
    if deck != "prepare.in":
        v.update(name=name, overwrite="yes")
    res = run_lammps(f"include {DECKS}/{deck}\n", runs, nprocs=ranks, name=f"in.{name}",
                     variables=v, timeout=6 * 3600)
    steps = sum(r["steps"] for r in res.runs)
    loop = sum(r["loop"] for r in res.runs)
    atoms = max((r["atoms"] for r in res.runs), default=0)
    return {"label": label, "ranks": ranks, "steps": steps, "loop": loop, "wall": res.wall,
            "atoms": atoms, "us_atom_step": loop * ranks / max(steps * atoms, 1) * 1e6}


def measure(presets: list[str], ranks=(1, 2), log=print) -> list[dict]:
    """Every deck of each preset on each rank count (prepare first: the lab decks use it)."""
    out = []
    for preset in presets:
        for n in ranks:
            for label, deck, extra in (QUICK if preset == "quick" else PAPER):
                r = run_deck(preset, n, label, deck, extra)
                r["preset"] = preset
                out.append(r)
                log(f"deck {preset} {label} on {n} rank(s): {r['steps']} steps, loop "
                    f"{r['loop']:.1f} s, wall {r['wall']:.1f} s (load {loadavg()})")
    return out


# ------------------------------------------------------------------------------------------
# a campaign's LAMMPS screen output (read only)

def campaign_log(path: Path) -> dict:
    text = path.read_text(errors="replace")
    log = parse_log(text)
    done = [r for r in log.runs if r.finished]
    # CPU time: each run's loop time x its '% CPU use'
    cpu = sum(r.loop * r.cpu_pct / 100.0 for r in done if r.cpu_pct is not None)
    # a lab run in progress: its planned steps and the step of its last thermo row
    m = re.search(r": (\d+) steps from step (\d+)", text)
    planned = int(m.group(1)) if m else None
    last = next((r.rows[-1][0] for r in reversed(log.runs) if r.rows), 0)
    return {"name": path.stem, "runs": len(done), "loop": sum(r.loop for r in done),
            "cpu": cpu, "planned": planned, "last_step": int(last),
            "steps": sum(r.steps for r in done), "procs": done[-1].procs if done else 0,
            "atoms": done[-1].atoms if done else 0, "wall": log.wall,
            "mtime": _dt.datetime.utcfromtimestamp(path.stat().st_mtime),
            "finished": log.wall is not None}


def campaign(logdir: Path) -> list[dict]:
    return [campaign_log(p) for p in sorted(Path(logdir).glob("*.out"))]


# ------------------------------------------------------------------------------------------
# projection per figure group

def lab_steps(deck: str, v: dict, inertial: float) -> int:
    """Steps of a lab run at the strain rate of p0 (decks' formulas; the undrained and cyclic
    walls decks slow down as p' falls, so theirs are lower bounds)."""
    p0 = float(v.get("p0", 100e3))
    rate = inertial / (D50 * math.sqrt(RHO / p0))
    if deck == "triaxial_drained":
        ea, d = float(v.get("ea_max", 0.2)), float(v.get("loop_depth", 0.005))
        loops = sum(float(v.get(k, x)) < ea for k, x in (("loop1", .05), ("loop2", .1), ("loop3", .15)))
        path = ea + 2 * d * loops
    elif deck == "triaxial_undrained":
        path = float(v.get("ea_max", 0.2))
    elif deck == "cyclic":
        path = 4 * float(v.get("amplitude", 0.002)) * int(v.get("cycles", 50))
    else:    # oedometer: 2.2 ramp times
        path = 2.2 * float(v.get("oedo_strain", 0.08))
    return math.ceil(path / (rate * DT_LAB))


def run_vars(cfg: dict, run: str) -> dict:
    """A run's deck variables at the paper preset: its sample's, then its own."""
    def paper(d):
        return {k: (x.get("paper") if isinstance(x, dict) else x) for k, x in d.items()}
    r = cfg["runs"][run]
    v = paper(cfg["samples"][r["sample"]])
    v.update(paper(r.get("vars", {})))
    return {k: x for k, x in v.items() if x is not None}


def projection(step_s: float, prep_s: float, prep_e_s: float) -> list[str]:
    """Markdown rows: each figure group's runs, steps and time at the fast (I = 1e-3) and paper
    (I = 1e-4) levels, from a cost per lab step and the preparation times measured."""
    import yaml
    cfg = yaml.safe_load(CONFIG.read_text())
    rows = []
    tot = {"fast": 0.0, "paper": 0.0}

    def prep_time(samples):
        t = 0.0
        for s in samples:
            te = cfg["samples"][s].get("target_e", {})
            t += prep_e_s if (te.get("paper") if isinstance(te, dict) else te) else prep_s
        return t

    every = set()
    for key, g in cfg["groups"].items():
        samples = set(g.get("samples", [])) | {cfg["runs"][r]["sample"] for r in g["runs"]}
        every |= samples
        prep = prep_time(samples)
        steps = {}
        for lev, inertial in (("fast", 1e-3), ("paper", 1e-4)):
            steps[lev] = sum(lab_steps(cfg["runs"][r]["deck"], run_vars(cfg, r), inertial)
                             for r in g["runs"])
        t = {lev: (prep + steps[lev] * step_s) / 3600 for lev in steps}
        for lev in t:
            tot[lev] += steps[lev] * step_s / 3600
        rows.append(f"| {g['title']} | {len(samples)} | {len(g['runs'])} | {steps['fast']:.3g} | "
                    f"{t['fast']:.1f} | {steps['paper']:.3g} | {t['paper']:.1f} |")
    p_all = prep_time(every) / 3600
    rows.append(f"| **all groups** (each sample prepared once) | {len(every)} | "
                f"{sum(len(g['runs']) for g in cfg['groups'].values())} | | "
                f"{tot['fast'] + p_all:.1f} | | {tot['paper'] + p_all:.1f} |")
    return rows


def projection_table(step_s: float, prep_s: float, prep_e_s: float) -> list[str]:
    """Markdown: the projection's header, its rows (projection()) and a blank line."""
    return (["| figure group | samples | runs | steps, fast (I = 1e-3) | hours, fast | "
             "steps, paper (I = 1e-4) | hours, paper |", "|---|---|---|---|---|---|---|"]
            + projection(step_s, prep_s, prep_e_s) + [""])


# ------------------------------------------------------------------------------------------

def _deck_table(rows: list[dict], when: _dt.datetime, at: str, load0: str, load1: str,
                what: str = "") -> list[str]:
    """Markdown: the sentence that says when and how, then one row per deck run."""
    L = [f"Measured by `bench/run_bench.py --decks{what}` on {when:%Y-%m-%d %H:%M} UTC, commit "
         f"{at}, load average {load0} before, {load1} after: each deck run as a "
         "user runs it (`.venv/bin/lmp -in decks/<deck>.in -var preset P`, the lab decks "
         "on the sample `prepare` made), on 1 and 2 ranks. Loop time: LAMMPS' loop "
         "times of all the deck's runs added; wall: the whole process; µs per atom-step: "
         "loop time × ranks / (steps × spheres).\n",
         "| preset | deck | ranks | steps | loop (s) | wall (s) | µs per atom-step | "
         "2 ranks: speedup (wall) |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        one = next((x for x in rows if x["preset"] == r["preset"] and x["label"] == r["label"]
                    and x["ranks"] == 1), None)
        sp = f"{one['wall'] / r['wall']:.2f}" if r["ranks"] == 2 and one else "–"
        L.append(f"| {r['preset']} | {r['label']} | {r['ranks']} | {r['steps']} | "
                 f"{r['loop']:.1f} | {r['wall']:.1f} | {r['us_atom_step']:.3f} | {sp} |")
    return L + [""]


CAMPAIGN = "**Paper size, measured in a campaign**"


def campaign_block(text: str | None) -> str | None:
    """The campaign table of a decks' section as written (its title up to the projection or the
    notes), or None."""
    i = text.find(CAMPAIGN) if text else -1
    if i < 0:
        return None
    ends = [k for k in (text.find("**Projection for each figure group", i),
                        text.find("Notes on these numbers", i)) if k > i]
    return text[i:min(ends + [len(text)])].rstrip() + "\n"


def write(measured: list[dict], logs: list[dict], path: Path, when: _dt.datetime, load0: str,
          load1: str, logdir: Path | None, campaign_note: str = "", proj=None,
          at: str | None = None, kept: dict | None = None,
          kept_campaign: str | None = None) -> None:
    """The decks' section of the report at path. kept: the raw numbers of an earlier paper-size
    measurement (PAPER_RAW), shown in a table of their own when this run did not measure the
    paper decks; kept_campaign: the campaign table as last written, kept when this run read no
    campaign logs."""
    L = ["## Time to solution of the decks\n"]
    if measured:
        paper_too = " --decks-paper" if any(r["preset"] == "paper" for r in measured) else ""
        L += _deck_table(measured, when, at or commit(), load0, load1, paper_too)
    if kept and not any(r["preset"] == "paper" for r in measured):
        L.append(f"**Paper size**, from `{PAPER_RAW.relative_to(ROOT)}` (not measured again "
                 "by this run):\n")
        L += _deck_table([r for r in kept["measured"] if r["preset"] == "paper"],
                         _dt.datetime.fromisoformat(kept["when"]), kept["commit"],
                         kept["load0"], kept["load1"], " --decks-paper")
        measured = measured + kept["measured"]
    if logs:
        L.append(f"**Paper size, measured in a campaign** (its LAMMPS screen output, "
                 f"`{logdir}/*.out`, read on {when:%Y-%m-%d %H:%M} UTC; load average then "
                 f"{load1}){campaign_note}\n")
        L += ["| log | finished | runs | steps | loop time (s) | wall (s) | ms per step | "
              "CPU ms per step | last written (UTC) |", "|---|---|---|---|---|---|---|---|---|"]
        for c in logs:
            wall = f"{c['wall']}" if c["wall"] is not None else "–"
            ms = f"{c['loop'] / c['steps'] * 1e3:.2f}" if c["steps"] else "–"
            cms = f"{c['cpu'] / c['steps'] * 1e3:.2f}" if c["steps"] else "–"
            state = "yes" if c["finished"] else (
                f"no: at step {c['last_step']} of {c['planned']}" if c["planned"] else "no")
            L.append(f"| {c['name']} | {state} | {c['runs']} | {c['steps']} | {c['loop']:.0f} | "
                     f"{wall} | {ms} | {cms} | {c['mtime']:%H:%M} |")
        L.append("")
    elif kept_campaign:
        L.append(kept_campaign)
    paper = {r["label"]: r for r in measured if r["preset"] == "paper" and r["ranks"] == 1}
    keys = ("drained to 20 %, I = 1e-3", "prepare, target_e 0.71", "prepare")
    if all(k in paper for k in keys):
        dr, pe, pp = (paper[k] for k in keys)
        step_s = dr["loop"] / dr["steps"]
        L.append(f"**Projection for each figure group from the decks measured above** "
                 f"(workflow/config.yaml; 1 rank, one job after the other): steps from the "
                 f"strain paths at the strain rate of p0{' (as in the campaign projection below)' if proj else ''} × "
                 f"{step_s * 1e3:.2f} ms per step (the paper-size drained test at I = 1e-3), "
                 f"plus {pe['loop'] / 60:.1f} min per sample prepared with target_e or "
                 f"{pp['loop'] / 60:.1f} min without, loop times. Two 1-rank jobs at a time on "
                 "2 cores take about half the total.\n")
        L += projection_table(step_s, pp["loop"], pe["loop"])
    if proj:
        dr, pe, pp = (campaign_log(Path(x)) for x in proj)
        step_s = dr["loop"] / dr["steps"]
        L.append(f"**Projection for each figure group** (workflow/config.yaml; 1 rank, one job "
                 f"after the other): steps from the strain paths at the strain rate of p0 "
                 f"(dt = {DT_LAB:.4g} s, d50 = {D50 * 1e3:.2f} mm; the undrained and cyclic "
                 f"wall decks slow down as p' falls, so theirs are lower bounds; the drained "
                 f"decks' rate follows p' too, faster as p' rises, slower with the true rate's "
                 f"1 − εa: to 50 % at N = 5100 about the count at p0, validation/REPORT.md, "
                 f"Figs. 13-14) × "
                 f"{step_s * 1e3:.2f} ms per step (`{dr['name']}`, {dr['steps']} steps), plus "
                 f"{pe['loop'] / 60:.1f} min per sample prepared with target_e (`{pe['name']}`) "
                 f"or {pp['loop'] / 60:.1f} min without (`{pp['name']}`), loop times. Two jobs "
                 "on 2 cores take about half the total, if the machine is otherwise idle.\n")
        L += projection_table(step_s, pp["loop"], pe["loop"])
        if dr["cpu"] > 0 and pe["cpu"] > 0:
            pcpu = pp["cpu"] if pp["cpu"] > 0 else pp["loop"]
            L.append(f"The same with CPU times (loop time × LAMMPS' %CPU: what a job costs on a "
                     f"core of its own, {dr['cpu'] / dr['steps'] * 1e3:.2f} ms per step, "
                     f"{pe['cpu'] / 60:.1f} and {pcpu / 60:.1f} min per sample), i.e. the "
                     "projection for a machine without other work:\n")
            L += projection_table(dr["cpu"] / dr["steps"], pcpu, pe["cpu"])
    L.append("Notes on these numbers (hand-written): [docs/performance.md](../docs/performance.md#"
             "the-decks-time-to-solution-notes).\n")
    write_section("decks", "\n".join(L) + "\n", path)


def main_decks(args, log=print) -> None:
    """run_bench.py --decks [--decks-paper] [--campaign-logs DIR]"""
    when, load0 = _dt.datetime.utcnow(), loadavg()
    presets = ["quick"] + (["paper"] if args.decks_paper else [])
    if getattr(args, "decks_raw", None):
        raw = json.loads(Path(args.decks_raw).read_text())
        measured, when = raw["measured"], _dt.datetime.fromisoformat(raw["when"])
        load0, load_end, at = raw["load0"], raw["load1"], raw["commit"]
    else:
        at = commit()
        measured = measure(presets, log=log) if not args.campaign_only else []
        load_end = loadavg()
        if measured:
            raw = json.dumps({"when": when.isoformat(), "load0": load0, "load1": load_end,
                              "commit": at, "measured": measured}, indent=1)
            WORK.mkdir(parents=True, exist_ok=True)
            raw_path = WORK / f"decks_{when:%Y%m%d_%H%M%S}.json"
            raw_path.write_text(raw)
            if any(r["preset"] == "paper" for r in measured):
                PAPER_RAW.write_text(raw + "\n")
            log(f"raw numbers: {raw_path}")
    kept = json.loads(PAPER_RAW.read_text()) if PAPER_RAW.exists() else None
    logs = campaign(args.campaign_logs) if args.campaign_logs else []
    out = getattr(args, "out", None) or RESULTS
    old = section("decks", out)
    if args.campaign_only and old is not None:
        # keep the measured table of the last run, refresh only the campaign part
        cut = old.find(CAMPAIGN)
        keep = old[:cut] if cut >= 0 else old.split("Notes on these numbers")[0]
        write([], logs, out, when, load0, loadavg(), args.campaign_logs,
              args.campaign_note or "", args.projection)
        new = section("decks", out).replace("## Time to solution of the decks\n\n", "", 1)
        write_section("decks", keep.rstrip() + "\n\n" + new, out)
    else:
        write(measured, logs, out, when, load0, load_end, args.campaign_logs,
              args.campaign_note or "", args.projection, at, kept,
              None if logs else campaign_block(old))
    log(f"written the decks' section of {out}")


if __name__ == "__main__":
    sys.exit("run it through bench/run_bench.py --decks")
