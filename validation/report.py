"""validation/REPORT.md: the summary of the paper's claims first (claim, paper, ours mean ±
spread over the seeds, verdict), then for each figure group its figures, its claims with the
numbers that test them and their verdicts, the numbers of its runs and their wall time.

    python validation/report.py section --config workflow/config.yaml --level fast --group 7 -o OUT/sections/fig7.md
    python validation/report.py levels --config workflow/config.yaml --level fast -o OUT/sections/levels.md
    python validation/report.py assemble --config workflow/config.yaml --level fast -o OUT/REPORT.md
    python validation/report.py claims [--config workflow/config.yaml]     # the claims table as read

The claims, their tolerances and the runs they need are docs/model.md §9 (the claims table,
read by validation/claims.py, which measures and judges them on each seed: reproduced / within
scatter / not reproduced / not run / not measured). Every number is the mean ± standard
deviation over the seeds the group was run on (workflow/config.yaml seeds).

`levels`: the same run at the two fidelity levels (config compare_levels: paper vs fast, the
mixture drained test of Fig. 7), q and εv at εa = 5, 10, 20 % and their differences; the
assembled report has it after its figure group's section.

`assemble` also says, for each section, which commits changed the decks or the plugin's source
(WATCHED) after the commit its runs were made at: a section is not rewritten until its runs are
made again, and a reader must know that its numbers predate those changes.

The numbers are read from what the decks wrote (thermo.txt, summary.json, the sample's .json,
log.lammps) — the quantities are the decks' own (compute contact/phases, fix tropdem/cell);
this file and validation/claims.py only pick values at given strains and compare them.
Workflow: workflow/Snakefile.
"""
from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import os
import platform
import re
import socket
import subprocess
import tempfile
import sys
from pathlib import Path

import numpy as np
import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import claims as C  # noqa: E402
from claims import (NOT_MEASURED, NOT_REPRODUCED, NOT_RUN, REPRODUCED, VERDICT_RE,  # noqa: E402,F401
                    VERDICTS, WITHIN, ConfigRun, read_sample, read_thermo, wall_seconds)

ROOT = Path(__file__).resolve().parent.parent


def sample_seconds(runs_dir: Path, key: str) -> float | None:
    return wall_seconds(runs_dir / "samples" / f"{key}_prep" / "log.lammps")


# ----------------------------------------------------------------------------- formatting
def f(x, fmt=".3g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return format(x, fmt)


def kpa(x) -> str:
    return f(None if x is None else x / 1e3, ".1f")


def pct(x) -> str:
    return f(None if x is None else 100 * x, ".2f")


def table_md(header: list[str], rows: list[list[str]]) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(out) + "\n"


def spread(values: list[float], scale: float = 1.0, fmt: str = ".3g") -> str:
    """mean ± sd over the seeds (the value alone for one; '–' without any)."""
    v = np.array([x for x in values if x is not None and math.isfinite(x)], dtype=float) * scale
    if v.size == 0:
        return "–"
    if fmt == ".3g":
        return C.num(float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else math.nan, v.size)
    s = format(float(v.mean()), fmt)
    return s + (f" ± {C.num(float(v.std(ddof=1)))}" if v.size > 1 else "")


# ----------------------------------------------------------------------------- numbers
STRAINS = (0.01, 0.05, 0.10, 0.20, 0.25, 0.30, 0.50)


def safe(fn, *a):
    try:
        return fn(*a)
    except (C.NotMeasured, KeyError, ValueError, IndexError):
        return math.nan


def sample_rows(keys: list[str], by_seed: dict[int, dict]) -> list[list[str]]:
    """A row per sample key: e, fine share, A, mu_comp, overlaps (mean ± sd over the seeds)."""
    rows = []
    for k in keys:
        ss = [s for s in (by_seed[seed].get(k) for seed in by_seed) if s is not None]
        if not ss:
            rows.append([k] + ["not run"] * 5 + ["0"])
            continue
        g = lambda name: [float(s[name]) if name in s else math.nan for s in ss]  # noqa: E731
        rows.append([k, spread(g("e"), fmt=".3f"), spread(g("fine_fraction"), 100), spread(g("A")),
                     spread(g("mu_comp")), spread(g("overlaps"), fmt=".0f"), str(len(ss))])
    return rows


def run_rows(keys: list[str], runs: dict[tuple[str, int], ConfigRun]) -> dict[str, list[list[str]]]:
    """The runs' numbers by test kind, mean ± sd over the seeds."""
    out: dict[str, list[list[str]]] = {}
    for k in keys:
        rs = [r for (key, _), r in runs.items() if key == k and r.ok]
        deck = next(r.deck for (key, _), r in runs.items() if key == k)
        label = next(r.label for (key, _), r in runs.items() if key == k)
        n = str(len(rs))
        if deck == "triaxial_drained":
            emax = max((r.ea_max() for r in rs), default=0)
            pts = [e for e in STRAINS if e <= emax + 1e-9]
            row = [label, ", ".join(f"{100 * e:.0f} %: {spread([safe(r.at, 'q', e) for r in rs], 1e-3)}" for e in pts) or "not run",
                   ", ".join(f"{100 * e:.0f} %: {spread([safe(r.at, 'ev', e) for r in rs], 100)}" for e in pts) or "not run", n]
        elif deck == "triaxial_undrained":
            row = [label, spread([float(r.t["e"][0]) for r in rs], fmt=".3f"),
                   spread([r.ea_max() for r in rs], 100), spread([float(r.t["p"][-1]) for r in rs], 1e-3),
                   spread([float(r.t["q"][-1]) for r in rs], 1e-3),
                   spread([float(r.t["q"][-1] / r.t["p"][-1]) for r in rs]),
                   spread([safe(lambda x: C.end_m(x, 0.05)[2], r) for r in rs]),
                   spread([safe(lambda x: C.end_m(x, 0.05)[3], r) for r in rs]), n]
        elif deck == "oedometer":
            row = [label, spread([float(r.t["e"][0]) for r in rs], fmt=".3f"),
                   spread([safe(lambda x: float(x.t["p"].max()), r) for r in rs], 1e-3),
                   spread([safe(lambda x: C.knee(x)[0], r) for r in rs], 1e-3),
                   spread([safe(C.ocr, r, 0.5) for r in rs]),
                   spread([safe(lambda x: C.k0_path(x)[0], r) for r in rs], fmt=".3f"),
                   spread([safe(lambda x: C.k0_path(x)[1], r) for r in rs], fmt=".3f"),
                   spread([safe(lambda x: C.k0_path(x)[2], r) for r in rs], fmt=".3f"), n]
        else:
            row = [label, spread([safe(lambda x: float(x.t["cycle"].max()), r) for r in rs]),
                   spread([safe(C.cyc_ratio, r, 0.5) for r in rs], fmt=".3f"),
                   spread([safe(C.cyc_ratio, r, 1.0) for r in rs], fmt=".3f"), n]
        out.setdefault(deck, []).append(row)
    return out


RUN_HEADERS = {
    "triaxial_drained": ["run", "q (kPa) at εa", "εv (%) at εa", "seeds"],
    "triaxial_undrained": ["run", "e", "εa reached (%)", "p′ at the end (kPa)", "q at the end (kPa)",
                           "M = q/p′ at the end", "change of q/p′ over the last 5 % (%)",
                           "change of p′ over the last 5 % (%)", "seeds"],
    "oedometer": ["run", "e0", "largest p′ (kPa)", "apparent p′c (kPa, e–log p′)", "OCR (1: yields at once)",
                  "K0 at the largest σ′v (NC)", "K0 on unloading at OCR 2", "K0 at the end", "seeds"],
    "cyclic": ["run", "cycles", "p′/p′0 at half the cycles", "p′/p′0 at the end", "seeds"],
}




# ----------------------------------------------------------------------------- levels
def levels_title(cfg: dict) -> str:
    c = cfg["compare_levels"]
    ref, cheap = (cfg["levels"][c[k]] for k in ("reference", "cheap"))
    return (f"Level `{c['reference']}` (I = {ref.get('inertial', '–')}) vs level `{c['cheap']}` "
            f"(I = {cheap.get('inertial', '–')}): {cfg['runs'][c['run']]['label']}, "
            f"{cfg['groups'][c['group']]['title'].split(':')[0]}")


def levels_section(cfg: dict) -> str:
    """What the cheaper level costs in accuracy: q and εv of the same run (config
    compare_levels: the mixture drained test of Fig. 7) at the two levels, at the listed axial
    strains, and their differences; each level's run with its finishing date, 'not run' if it
    is missing."""
    c = cfg["compare_levels"]
    names = (c["reference"], c["cheap"])
    runs = {}
    for lv in names:
        runs[lv] = ConfigRun(c["run"], cfg, Path(f"runs/{cfg['levels'][lv]['preset']}"), lv)
    prov = provenance([r.dir / "summary.json" for r in runs.values()])
    out = [f"## {levels_title(cfg)}", "",
           f"The same sample and run (`{c['run']}`, workflow/config.yaml) at the two levels, "
           f"which differ only in the inertial number; runs made at commit "
           f"{prov['run_commits']}; section written {prov['written']} at commit "
           f"{prov['commit']} on {prov['machine']}.", "", "**Runs**", ""]
    rows = []
    for lv, r in runs.items():
        if not r.ok:
            rows.append([f"`{lv}`", str(cfg["levels"][lv].get("inertial", "–")), "not run",
                         "–", "–", "–"])
            continue
        done = provenance([r.dir / "summary.json"])["runs"].split(" – ")[0]
        inum = r.t.get("inum")
        rows.append([f"`{lv}`", f(r.summary.get("inertial_target")),
                     f(float(np.nanmax(inum))) if inum is not None and inum.size else "–",
                     f"`{r.dir.as_posix()}`, finished {done}", pct(float(r.t["ea"].max())),
                     f(r.seconds / 60, ".1f") if r.seconds else "–"])
    out += [table_md(["level", "I target", "largest I measured", "run", "εa reached (%)",
                      "wall time (min)"], rows)]
    ref, cheap = (runs[lv] for lv in names)
    rows = []
    for e in c["strains"]:
        vals = {}
        for lv, r in runs.items():
            vals[lv] = (r.at("q", e), r.at("ev", e)) if r.ok else (math.nan, math.nan)
        (q0, v0), (q1, v1) = vals[names[0]], vals[names[1]]
        dq = q1 - q0
        rows.append([pct(e), kpa(q0), kpa(q1), kpa(dq),
                     pct(dq / q0) if math.isfinite(dq) and q0 else "–",
                     pct(v0), pct(v1), pct(v1 - v0)])
    out += ["**q and εv at the axial strains**", "",
            table_md(["εa (%)", f"q `{names[0]}` (kPa)", f"q `{names[1]}` (kPa)",
                      f"Δq = `{names[1]}` − `{names[0]}` (kPa)", f"Δq / q `{names[0]}` (%)",
                      f"εv `{names[0]}` (%)", f"εv `{names[1]}` (%)",
                      f"Δεv = `{names[1]}` − `{names[0]}` (% points)"], rows)]
    if not (ref.ok and cheap.ok):
        missing = [f"`{lv}`" for lv, r in runs.items() if not r.ok]
        out += [f"not run: level {' and '.join(missing)} (`make paper LEVEL="
                f"{names[0] if not ref.ok else names[1]} FIG=levels`); '–' where a value needs it.", ""]
    return "\n".join(out)


# ----------------------------------------------------------------------------- provenance
def git(*args: str) -> str:
    try:
        return subprocess.run(["git", *args], cwd=ROOT, stdout=subprocess.PIPE,
                              stderr=subprocess.DEVNULL, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def machine() -> str:
    cpu = platform.processor() or "?"
    try:
        for ln in Path("/proc/cpuinfo").read_text().splitlines():
            if ln.startswith("model name"):
                cpu = ln.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{socket.gethostname()} ({cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()})"


def run_commits(paths: list[Path]) -> str:
    """The commits the summaries say their runs were made at (tropdem_json's tropdem_commit),
    'not recorded' for summaries written before it was recorded or without the launcher."""
    seen = []
    for p in paths:
        if p.is_file():
            c = str(json.loads(p.read_text()).get("tropdem_commit", "unknown"))
            c = "not recorded" if c == "unknown" else c
            if c not in seen:
                seen.append(c)
    return ", ".join(seen) or "–"


# what a section's numbers depend on: a change here after its runs makes them out of date
WATCHED = ("decks", "pair_styles/src")
PATHSPEC = (*WATCHED, ":(exclude)*.md")        # their manual pages do not change a number
RUN_COMMITS = re.compile(r"at commit ([0-9a-f]{7,40}(?:, [0-9a-f]{7,40})*);")


def short(text: str, n: int = 140) -> str:
    return text if len(text) <= n else text[:n - 1].rstrip() + "…"


def claims_at(rev: str) -> list[dict] | None:
    """The claims table (docs/model.md §9, parsed by claims.read_claims) at commit rev; None
    where that version has none."""
    text = git("show", f"{rev}:docs/model.md")
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "model.md"
        path.write_text(text)
        try:
            return C.read_claims(path)
        except ValueError:
            return None


def claims_changed() -> str:
    """'<hash> <date>' of the newest commit that changed validation/claims.py or a row of the
    claims table (docs/model.md §9; the rest of docs/model.md does not judge a run), '' if none."""
    for line in git("log", "--format=%h %cs", "--", "docs/model.md", "validation/claims.py").splitlines():
        c = line.split()[0]
        if c == "unknown":
            return ""
        if "validation/claims.py" in git("show", "--format=", "--name-only", c).split():
            return line
        if claims_at(c) != claims_at(f"{c}^"):
            return line
    return ""


def watched_history() -> list[str]:
    """Every commit of HEAD that changed PATHSPEC, newest first (short hashes)."""
    return git("rev-list", "--abbrev-commit", "HEAD", "--", *PATHSPEC).split()


def changes_since(body: str, history: list[str]) -> list[str] | None:
    """The commits (short hashes, newest first) that changed WATCHED after any of the run
    commits a section's provenance line names; None when it names none or git does not know one
    of them (a shallow clone, a commit never pushed). history: watched_history(), for the order."""
    m = RUN_COMMITS.search(body)
    if m is None:
        return None
    seen: set[str] = set()
    for c in m.group(1).split(", "):
        out = git("rev-list", "--abbrev-commit", f"{c}..HEAD", "--", *PATHSPEC)
        if out == "unknown":
            return None
        seen.update(out.split())
    return [h for h in history if h in seen]


def provenance(paths: list[Path]) -> dict:
    stamps = [p.stat().st_mtime for p in paths if p.is_file()]
    fmt = lambda s: dt.datetime.fromtimestamp(s, dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")  # noqa: E731
    # the report's own outputs (validation/, tracked) being rewritten is not a dirty tree
    dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!validation")
    return {"runs": (f"{fmt(min(stamps))} – {fmt(max(stamps))}" if stamps else "–"),
            "run_commits": run_commits(paths),
            "written": fmt(dt.datetime.now(dt.timezone.utc).timestamp()),
            "commit": git("rev-parse", "--short", "HEAD") + (" (with uncommitted changes)" if dirty else ""),
            "machine": machine()}



# ----------------------------------------------------------------------------- writers
# the figures the report shows: OUT/figures/fig<G>/ (workflow/post.py figures --shown), with
# their list figures.txt; the one folder of figures git keeps (tropdem-post's report of each
# group, OUT/fig<G>/, is remade by `make paper` and ignored)
SHOWN = "figures"


def shown_dir(out_dir: Path, group: str) -> Path:
    return Path(out_dir) / SHOWN / f"fig{group}"


def figure_lines(out_dir: Path, group: str, report_dir: Path) -> list[str]:
    lst = shown_dir(out_dir, group) / "figures.txt"
    if not lst.is_file():
        return ["(no figures)"]
    lines = []
    for ln in lst.read_text().splitlines():
        path, what = ln.split("\t", 1)
        if path == "MISSING":
            lines.append(f"- not drawn: {what}")
        else:
            rel = os.path.relpath(Path(path).resolve(), report_dir.resolve())
            lines.append(f"- ![{what}]({rel}) {what}")
    return lines or ["(no figures: the numbers below are the group's result)"]


def paper_lines(results: list[dict]) -> list[str]:
    """What the paper states that the group's figures show: each claim's words (docs/model.md
    §9, with the manuscript's line numbers) and its verdict here."""
    # the verdict not in bold: the bold ones (VERDICT_RE) are the claims table's, counted
    return [f"- {C.fig_label(r['claim'])} (`{r['claim']['id']}`, {r['verdict']}): "
            f"{r['claim']['paper']}" for r in results]


CLAIM_HEADER = ["claim", "paper", "test", "ours (mean ± sd over the seeds)", "seeds passing", "verdict"]


def claim_row(res: dict) -> list[str]:
    c = res["claim"]
    params = "; ".join(f"{k} = {v:g}" for k, v in c["params"].items())
    test = c["passes"] + (f" ({params})" if params else "")
    measured = res["verdict"] not in (NOT_RUN, NOT_MEASURED)
    return [f"`{c['id']}`", f"{C.fig_label(c)}: {c['paper']}", test, C.ours(res),
            f"{res['passing']} of {len(res['seeds'])}" if measured else "–", f"**{res['verdict']}**"]


def section(cfg: dict, level: str, group: str, report_dir: Path, claims: list[dict] | None = None) -> str:
    lv = cfg["levels"][level]
    runs_dir = Path(f"runs/{lv['preset']}")
    g = cfg["groups"][group]
    claims = C.read_claims() if claims is None else claims
    seeds = C.group_seeds(cfg, level, group)
    run_keys, sample_keys = C.group_items(cfg, group, claims)
    loader = C.Loader(cfg, runs_dir, level)
    results = [C.evaluate(c, cfg, loader) for c in claims if c["group"] == str(group)]
    runs = {(k, s): ConfigRun(k, cfg, runs_dir, level, s) for k in run_keys for s in seeds}
    samples = {s: {k: read_sample(runs_dir, k + C.seed_suffix(cfg, s)) for k in sample_keys} for s in seeds}
    prov = provenance([r.dir / "summary.json" for r in runs.values()]
                      + [runs_dir / "samples" / f"{k}{C.seed_suffix(cfg, s)}.json"
                         for s in seeds for k in sample_keys])
    inertial = lv.get("inertial") or next((r.summary["inertial_target"] for r in runs.values()
                                            if r.ok and "inertial_target" in r.summary), "–")
    out = [f"## {g['title']}", "",
           f"Level `{level}` (preset {lv['preset']}, I = {inertial}), seeds {', '.join(map(str, seeds))}; "
           f"runs finished {prov['runs']} at commit {prov['run_commits']}; section written "
           f"{prov['written']} at commit {prov['commit']} on {prov['machine']}.", "",
           "**The paper** (its words, docs/model.md §9, with the manuscript's line numbers; the "
           "verdicts below)", ""]
    out += paper_lines(results) + [""]
    figs = "; ".join(
        (["one seed"] if len(seeds) == 1 else [])
        + ([f"samples on {len(seeds)} seeds: per sample the seeds' mean (line), their min–max "
            "band (shaded) and each seed (dots)"] if len(seeds) > 1 and g.get("sample_plot") else [])
        + ([f"runs on {len(seeds)} seeds: the seeds' mean (thick), their min–max band (shaded; on "
            "the loading branch, over the range every seed reached) and each seed (thin); the "
            "figures coloured by cycle and the force networks are the first seed's"]
           if len(seeds) > 1 and g["runs"] else [])) or f"samples on {len(seeds)} seeds"
    out += [f"**Figures** ({figs})", ""]
    out += figure_lines(Path(lv["out"]), group, report_dir) + [""]
    out += ["**Claims** (docs/model.md §9; verdicts on the seed means and on each seed)", "",
            table_md(CLAIM_HEADER, [claim_row(r) for r in results])]
    # what the workflow's config says differs from the paper for this group (samples that
    # cannot be made, choices the paper leaves open): next to the verdicts it qualifies
    if g.get("notes"):
        out += ["", "**What differs from the paper, and what was investigated**", ""]
        out += [f"- {n}" for n in g["notes"]]
    out += ["", "**Numbers** (mean ± sd over the seeds)", "",
            table_md(["sample", "e", "fine share of the contacts (%)", "A", "mu_comp", "overlapping pairs",
                      "seeds"], sample_rows(sample_keys, samples))]
    for deck, rows in run_rows(run_keys, runs).items():
        out += [table_md(RUN_HEADERS[deck], rows)]
    timing = []
    for s in seeds:
        for k in sample_keys:
            sec = sample_seconds(runs_dir, k + C.seed_suffix(cfg, s))
            timing.append([f"sample {k}{C.seed_suffix(cfg, s)}", f(sec / 60, ".1f") if sec else "–"])
    for r in runs.values():
        timing.append([f"{r.deck} {r.dir.name}", f(r.seconds / 60, ".1f") if r.seconds else "–"])
    total = sum(sample_seconds(runs_dir, k + C.seed_suffix(cfg, s)) or 0 for s in seeds for k in sample_keys)
    total += sum(r.seconds or 0 for r in runs.values())
    out += [f"**Wall time** (LAMMPS, minutes; total {total / 3600:.2f} h)", "",
            table_md(["job", "minutes"], timing)]
    return "\n".join(out)


def campaign_time(cfg: dict, level: str) -> tuple[int, float, float]:
    """(jobs, wall hours, core-hours) of the distinct samples and runs the level's sections read
    (each once, though several groups share it): LAMMPS' wall time of each job's log.lammps,
    times its MPI ranks (summary mpi_ranks, 1 if not recorded)."""
    runs_dir = Path(f"runs/{cfg['levels'][level]['preset']}")
    seen: set[str] = set()
    n, wall, core = 0, 0.0, 0.0
    for g in cfg["groups"]:
        run_keys, sample_keys = C.group_items(cfg, g)
        for seed in C.group_seeds(cfg, level, g):
            sfx = C.seed_suffix(cfg, seed)
            jobs = [(f"sample {k}{sfx}", sample_seconds(runs_dir, k + sfx), read_sample(runs_dir, k + sfx))
                    for k in sample_keys]
            for k in run_keys:
                r = ConfigRun(k, cfg, runs_dir, level, seed)
                jobs.append((f"run {r.dir.name}", r.seconds, r.summary))
            for name, sec, summ in jobs:
                if name in seen or not sec:
                    continue
                seen.add(name)
                n += 1
                wall += sec / 3600
                core += sec / 3600 * float((summ or {}).get("mpi_ranks", 1))
    return n, wall, core


def claim_rows(body: str) -> list[list[str]]:
    """The rows of a section's claims table (cells of CLAIM_HEADER)."""
    lines = body.splitlines()
    head = "| " + " | ".join(CLAIM_HEADER) + " |"
    if head not in lines:
        return []
    rows = []
    for ln in lines[lines.index(head) + 2:]:
        if not ln.startswith("| "):
            break
        rows.append([c.strip() for c in ln.strip()[2:-2].split(" | ")])
    return rows


SUMMARY_HEADER = ["claim", "paper", "ours (mean ± sd over the seeds)", "verdict", "runs at commit",
                  "commits since its runs"]
# what was investigated for a claim (validation/differences.yaml): the section "what differs"
DIFFERENCES = ROOT / "validation" / "differences.yaml"


def read_differences(claims: list[dict], path: Path | None = None) -> dict[str, list[str]]:
    """claim id -> what was investigated (validation/differences.yaml `claims`, or path); an id
    that is not a row of the claims table is an error naming it."""
    path = DIFFERENCES if path is None else path
    if not path.is_file():
        return {}
    data = yaml.safe_load(path.read_text()) or {}
    out = data.get("claims") or {}
    ids = {c["id"] for c in claims}
    for cid, notes in out.items():
        if cid not in ids:
            raise ValueError(f"ERROR: {path.name}: claims: {cid} is not a claim of docs/model.md §9")
        if not isinstance(notes, list) or not all(isinstance(n, str) for n in notes):
            raise ValueError(f"ERROR: {path.name}: claims: {cid}: expected a list of texts")
    return out


def section_commits(body: str) -> str:
    """The run commits a section's provenance line names ('not recorded' without)."""
    m = RUN_COMMITS.search(body)
    return m.group(1) if m else "not recorded"


def differences(summary: list[list[str]], cfg: dict, investigated: dict[str, list[str]]) -> list[str]:
    """The section 'what differs from the paper and why': every claim not reproduced, within
    scatter or not measured with the paper's words, our numbers and what was investigated
    (validation/differences.yaml), then what the config says differs (each group's notes)."""
    open_rows = [r for r in summary if r[3].strip("*") in (NOT_REPRODUCED, WITHIN, NOT_MEASURED)]
    notes = [(g["title"], n) for g in cfg["groups"].values() for n in g.get("notes", [])]
    if not (open_rows or notes):
        return []
    out = ["## Not reproduced, and what differs from the paper and why", ""]
    if open_rows:
        out += ["The claims the runs do not reproduce (or whose seeds disagree), with the numbers and "
                "what was investigated (validation/differences.yaml):", ""]
    for r in open_rows:
        out.append(f"- {r[0]} ({r[3].strip('*')}): {r[1]} — ours: {r[2]}")
        tried = investigated.get(r[0].strip("`"), [])
        out += [f"  - investigated: {t}" for t in tried] or [
            "  - investigated: nothing recorded yet (validation/differences.yaml)"]
    if notes:
        out += ([""] if open_rows else []) + [
            "What the runs do differently from the paper, and why (workflow/config.yaml, each "
            "group's notes):", ""]
        out += [f"- {title.split(':')[0]}: {n}" for title, n in notes]
    return out + [""]


def assemble(cfg: dict, level: str, out: Path) -> str:
    lv = cfg["levels"][level]
    secdir = Path(lv["out"]) / "sections"
    claims = C.read_claims()
    investigated = read_differences(claims)
    parts = [f"# Validation report: tropdem against the paper (level `{level}`)", "",
             "Written by `validation/report.py` from the workflow's runs (`make paper LEVEL="
             f"{level}`, workflow/Snakefile, workflow/config.yaml). Each section has the date, "
             "commit and machine of its own runs. The claims, their tolerances and runs are the "
             "claims table of docs/model.md §9, committed before the runs; verdicts are computed "
             "from the measured numbers on the seed means and on each seed: reproduced (the means "
             "and every seed pass) / within scatter (the seeds disagree) / not reproduced (the means "
             "and every seed fail) / not run / not measured.", ""]
    if lv["preset"] == "quick":
        parts += ["**Quick level**: the decks' quick preset (400 spheres, D_max/D_min = 4, short "
                  "paths, no calibration): it exercises the workflow and this report; its verdicts "
                  "say nothing about the paper.", ""]
    bodies, summary, groups = [], [], []
    history = watched_history()
    changed: set[str] = set()

    def since(body: str) -> str:
        c = changes_since(body, history)
        if c is None:
            return "run commit not known"
        changed.update(c)
        return f"{len(c)}" + (f" (newest {c[0]})" if c else "")
    for key, g in cfg["groups"].items():
        p = secdir / f"fig{key}.md"
        if p.is_file():
            body = p.read_text()
            newer, at = since(body), section_commits(body)
            rows = {r[0].strip("`"): r for r in claim_rows(body)}
            # every claim of the table: one its section does not have (a section written
            # before the claim was in the table, or by an older report.py) is not run there
            summary += [[r[0], r[1], r[3], r[5], at, newer] if (r := rows.get(c["id"])) else
                        [f"`{c['id']}`", f"{C.fig_label(c)}: {c['paper']}",
                         f"– (not in its section: `make paper LEVEL={level} FIG={key}`)",
                         f"**{NOT_RUN}**", at, newer]
                        for c in claims if c["group"] == key]
            verdicts = VERDICT_RE.findall(body)
            counts = ", ".join(f"{verdicts.count(v)} {v}" for v in VERDICTS if verdicts.count(v))
            bodies.append(body)
        else:
            counts, newer = NOT_RUN, "–"
            summary += [[f"`{c['id']}`", f"{C.fig_label(c)}: {c['paper']}", "–", f"**{NOT_RUN}**", "–", "–"]
                        for c in claims if c["group"] == key]
            bodies.append(f"## {g['title']}\n\nnot run (`make paper LEVEL={level} FIG={key}`)\n")
        groups.append(f"| {g['title']} | {counts} | {newer} |")
        cmp = cfg.get("compare_levels", {})
        if key == cmp.get("group") and level in (cmp.get("reference"), cmp.get("cheap")):
            p = secdir / "levels.md"
            body = p.read_text() if p.is_file() else (
                f"## {levels_title(cfg)}\n\nnot run (`make paper LEVEL={level} FIG=levels`)\n")
            bodies.append(body)
            there = "not run" not in body
            groups.append(f"| {levels_title(cfg)} | {'measured' if there else NOT_RUN} | "
                          f"{since(body) if there else '–'} |")
    tally = [r[3] for r in summary]
    last = claims_changed()
    parts += ["## Summary: every claim of the paper", "",
              f"The claims table (docs/model.md §9) and its verdict code (validation/claims.py) last "
              f"changed at commit {last or 'unknown'} (the newest commit of `git log -- docs/model.md "
              "validation/claims.py` that changed claims.py or §9); "
              "each claim has the commit its section's runs were made at and the commits that changed "
              f"{' or '.join(f'`{w}/`' for w in WATCHED)} (not *.md) since (0: its numbers are those of "
              "the current code).", "",
              ", ".join(f"{sum(t == f'**{v}**' for t in tally)} {v}" for v in VERDICTS
                        if any(t == f"**{v}**" for t in tally)) + f" of {len(tally)} claims.", "",
              table_md(SUMMARY_HEADER, summary)]
    jobs, wall, core = campaign_time(cfg, level)
    parts += [(f"LAMMPS wall time of the {jobs} distinct jobs found (samples and runs, each once): "
               f"{wall:.2f} h, {core:.2f} core-hours (wall time × MPI ranks; each job's log.lammps; "
               "the machine of each section below).") if jobs else
              (f"LAMMPS wall time: not measured (no job's log.lammps under runs/{lv['preset']}/ "
               "where this report was assembled)."), ""]
    parts += differences(summary, cfg, investigated)
    parts += [f"| figure group | verdicts | commits changing {' or '.join(f'`{w}/`' for w in WATCHED)} "
              "(not *.md) since its runs |", "|---|---|---|"] + groups
    if changed:
        parts += ["", "Commits that changed the decks or the plugin after some section's runs, "
                  "newest first (those sections' numbers predate them; `git show HASH`):", ""]
        parts += [f"- {h} {short(git('log', '-1', '--format=%cs %s', h))}" for h in history if h in changed]
    return "\n".join(parts) + "\n\n" + "\n".join(bodies)


def claims_listing(cfg: dict) -> str:
    """The claims table as validation/claims.py reads it: id, parameters, runs (resolved)."""
    rows = []
    for c in C.read_claims():
        items = C.claim_items(c, cfg)
        rows.append([c["id"], "; ".join(f"{k} = {v:g}" for k, v in c["params"].items()) or "–",
                     "; ".join(f"{r} = {k}:{v}" for r, (k, v) in items.items())])
    return table_md(["claim", "parameters", "runs"], rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="validation/report.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    ap.add_argument("--config", type=Path, default=ROOT / "workflow" / "config.yaml",
                    help="the workflow's config (environment TROPDEM_WORKFLOW_CONFIG, JSON, "
                    "if set, is used instead: the Snakefile sets it)")
    for name in ("section", "assemble", "levels"):
        p = sub.add_parser(name)
        p.add_argument("--level", required=True)
        p.add_argument("-o", "--out", type=Path, required=True)
        if name == "section":
            p.add_argument("--group", required=True)
    sub.add_parser("claims", help="print the claims table as read (docs/model.md §9)")
    args = ap.parse_args(argv)
    # the workflow passes its config (config.yaml with the command line's overrides) this way
    env = os.environ.get("TROPDEM_WORKFLOW_CONFIG")
    cfg = json.loads(env) if env else yaml.safe_load(args.config.read_text())
    try:
        if args.cmd == "claims":
            print(claims_listing(cfg), end="")
            return 0
        if args.level not in cfg["levels"]:
            print(f"ERROR: --level {args.level}: unknown level (expected one of {', '.join(cfg['levels'])})",
                  file=sys.stderr)
            return 2
        report_dir = Path(cfg["levels"][args.level]["out"])
        if args.cmd == "section":
            if args.group not in cfg["groups"]:
                print(f"ERROR: --group {args.group}: unknown figure group (expected one of "
                      f"{', '.join(cfg['groups'])})", file=sys.stderr)
                return 2
            text = section(cfg, args.level, args.group, report_dir)
        elif args.cmd == "levels":
            text = levels_section(cfg)
        else:
            text = assemble(cfg, args.level, args.out)
    except ValueError as e:                      # a malformed claims table or config
        print(str(e) if str(e).startswith("ERROR") else f"ERROR: {e}", file=sys.stderr)
        return 2
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(args.out.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
