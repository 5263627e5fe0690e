"""validation/REPORT.md: for each figure group of the paper its figures, the paper's claims
(docs/model.md §9) in our words, the numbers measured in the runs that test them and a verdict
computed from those numbers.

    python validation/report.py section --config workflow/config.yaml --level fast --group 7 -o OUT/sections/fig7.md
    python validation/report.py levels --config workflow/config.yaml --level fast -o OUT/sections/levels.md
    python validation/report.py assemble --config workflow/config.yaml --level fast -o OUT/REPORT.md

`levels`: the same run at the two fidelity levels (config compare_levels: paper vs fast, the
mixture drained test of Fig. 7), q and εv at εa = 5, 10, 20 % and their differences; the
assembled report has it after its figure group's section.

`assemble` also says, for each section, which commits changed the decks or the plugin's source
(WATCHED) after the commit its runs were made at: a section is not rewritten until its runs are
made again, and a reader must know that its numbers predate those changes.

The numbers are read from what the decks wrote (thermo.txt, summary.json, the sample's .json,
log.lammps) — the quantities are the decks' own (compute contact/phases, fix tropdem/cell);
this file only picks values at given strains and compares them. Verdicts: `reproduced`,
`not reproduced`, `not run` (a run it needs is missing). Workflow: workflow/Snakefile.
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
import sys
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
REPRODUCED, NOT_REPRODUCED, NOT_RUN = "reproduced", "not reproduced", "not run"


# ----------------------------------------------------------------------------- reading runs
def read_thermo(path: Path) -> dict[str, np.ndarray]:
    """A deck's thermo.txt ('# name ...' header, rows; repeated headers are skipped)."""
    lines = path.read_text().splitlines()
    names = lines[0].lstrip("#").split()
    rows = [ln.split() for ln in lines[1:] if ln.strip() and not ln.startswith("#")]
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    return {n: data[:, k] for k, n in enumerate(names)}


def wall_seconds(log: Path) -> float | None:
    """Sum of LAMMPS' 'Total wall time: h:mm:ss' lines of a log (None if there is none)."""
    if not log.is_file():
        return None
    total, found = 0.0, False
    for m in re.finditer(r"Total wall time: (\d+):(\d+):(\d+)", log.read_text(errors="replace")):
        h, mi, s = map(int, m.groups())
        total += 3600 * h + 60 * mi + s
        found = True
    return total if found else None


class Run:
    """One lab run of the workflow (None fields when the run is missing)."""

    def __init__(self, key: str, cfg: dict, runs_dir: Path, level: str):
        r = cfg["runs"][key]
        self.key, self.label, self.deck = key, r["label"], r["deck"]
        self.dir = runs_dir / f"{level}_{key}"
        self.sample_key = r["sample"]
        self.sample = read_sample(runs_dir, r["sample"])
        self.ok = (self.dir / "summary.json").is_file() and (self.dir / "thermo.txt").is_file()
        self.t = read_thermo(self.dir / "thermo.txt") if self.ok else None
        self.summary = json.loads((self.dir / "summary.json").read_text()) if self.ok else None
        self.seconds = wall_seconds(self.dir / "log.lammps") if self.ok else None

    def loading(self) -> dict[str, np.ndarray]:
        """The rows where the axial strain reaches a new maximum (unload-reload loops left out)."""
        ea = self.t["ea"]
        keep = ea >= np.maximum.accumulate(ea) - 1e-12
        return {k: v[keep] for k, v in self.t.items()}

    def at(self, col: str, ea: float) -> float:
        """col at the axial strain ea on the loading branch (nan beyond the test's strain)."""
        b = self.loading()
        if ea > b["ea"].max() + 1e-9:
            return math.nan
        return float(np.interp(ea, b["ea"], b[col]))


def read_sample(runs_dir: Path, key: str) -> dict | None:
    p = runs_dir / "samples" / f"{key}.json"
    return json.loads(p.read_text()) if p.is_file() else None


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


def claim(text: str, fig: str, numbers: str, ok: bool | None) -> dict:
    verdict = NOT_RUN if ok is None else (REPRODUCED if ok else NOT_REPRODUCED)
    return {"text": text, "fig": fig, "numbers": numbers, "verdict": verdict}


def need(*runs: Run) -> bool:
    return all(r.ok for r in runs)


# ----------------------------------------------------------------------------- the groups
STRAINS = (0.01, 0.05, 0.10, 0.20, 0.25, 0.50)


def curve_rows(runs: list[Run]) -> str:
    """q and ev of each run at the usual axial strains (loading branch)."""
    rows = []
    for r in runs:
        if not r.ok:
            rows.append([r.label] + ["not run"] * 2)
            continue
        emax = r.t["ea"].max()
        pts = [e for e in STRAINS if e <= emax + 1e-9]
        rows.append([r.label, ", ".join(f"{pct(e)} %: {kpa(r.at('q', e))}" for e in pts),
                     ", ".join(f"{pct(e)} %: {pct(r.at('ev', e))}" for e in pts)])
    return table_md(["run", "q (kPa) at εa", "εv (%) at εa"], rows)


def dilation_onset(r: Run) -> tuple[float, float, float]:
    """(εa at the largest contraction, largest εv, final εv) on the loading branch."""
    b = r.loading()
    k = int(np.argmax(b["ev"]))
    return float(b["ea"][k]), float(b["ev"][k]), float(b["ev"][-1])


def group_5(cfg, runs, runs_dir, level):
    keys = cfg["groups"]["5"]["samples"]
    samples = [(k, read_sample(runs_dir, k)) for k in keys]
    have = [(k, s) for k, s in samples if s is not None]
    rows = [[k, str(s["overlaps"]), pct(s["fine_fraction"]), pct(1 - s["fine_fraction"]),
             f(s["e"], ".3f"), str(s["registry_pairs"])] for k, s in have]
    text = table_md(["sample", "overlapping pairs", "fine share (%)", "coarse share (%)", "e",
                     "registry pairs"], rows) if rows else ""
    ok = None
    if len(have) == len(keys) and len(have) >= 2:
        ov = [s["overlaps"] for _, s in have]
        fine = [s["fine_fraction"] for _, s in have]
        order = np.argsort(ov)
        ok = bool(np.all(np.diff(np.asarray(fine)[order]) < 0))
    nums = "fine share strictly decreasing with the overlaps (table)"
    if have:
        lo = min(have, key=lambda ks: ks[1]["fine_fraction"])
        nums += (f"; lowest fine share {pct(lo[1]['fine_fraction'])} % with {lo[1]['overlaps']} "
                 f"pairs (the paper's mixture: 71 %, Fig. 8)")
    claims = [claim("The more overlapping pairs at generation, the more coarse contacts "
                    "(registered while the overlaps push apart) after compaction: the fine share "
                    "falls steadily with the number of overlaps.", "5", nums, ok)]
    return text, claims


def group_7(cfg, runs, runs_dir, level):
    coarse, fine, mix = (runs[k] for k in cfg["groups"]["7"]["runs"])
    text = curve_rows([coarse, fine, mix])
    claims = []
    # Fig. 8: fine share before shearing
    s = mix.sample
    ff = s["fine_fraction"] if s else None
    claims.append(claim("About 71 % of the contacts of the mixture are fine before shearing.", "8",
                        f"fine share of the mixture sample: {pct(ff)} % (tolerance ±3 %)",
                        None if ff is None else abs(ff - 0.71) <= 0.03))
    # Fig. 7: coarse stiffest, highest q
    if need(coarse, fine, mix):
        qmax = {r.label: float(r.loading()["q"].max()) for r in (coarse, fine, mix)}
        q1 = {r.label: r.at("q", 0.01) for r in (coarse, fine, mix)}
        ok = (qmax[coarse.label] > max(qmax[fine.label], qmax[mix.label])
              and q1[coarse.label] > max(q1[fine.label], q1[mix.label]))
        nums = "; ".join(f"{k}: q_max {kpa(qmax[k])} kPa, q(1 %) {kpa(q1[k])} kPa" for k in qmax)
        claims.append(claim("The all-coarse sample is the stiffest and reaches the highest q.", "7",
                            nums, ok))
    else:
        claims.append(claim("The all-coarse sample is the stiffest and reaches the highest q.", "7",
                            "", None))
    # coarse dilates from ~11 %
    if need(coarse):
        ea_c, evmax, evend = dilation_onset(coarse)
        ok = 0.08 <= ea_c <= 0.14 and evend < evmax - 1e-3
        nums = (f"largest contraction εv = {pct(evmax)} % at εa = {pct(ea_c)} %, final εv = "
                f"{pct(evend)} % at εa = {pct(coarse.t['ea'].max())} % (onset expected in 8–14 %)")
    else:
        ok, nums = None, ""
    claims.append(claim("The all-coarse sample contracts, then dilates from εa ≈ 11 %.", "7", nums, ok))
    # fine contracts throughout
    if need(fine):
        ea_f, evmax, evend = dilation_onset(fine)
        ok = evend >= evmax - 1e-3
        nums = f"final εv {pct(evend)} %, largest εv {pct(evmax)} % (at εa = {pct(ea_f)} %)"
    else:
        ok, nums = None, ""
    claims.append(claim("The all-fine sample contracts throughout the test.", "7", nums, ok))
    # mixture between
    if need(coarse, fine, mix):
        e_end = min(r.t["ea"].max() for r in (coarse, fine, mix))
        q = [r.at("q", e_end) for r in (coarse, mix, fine)]
        ev = [r.at("ev", e_end) for r in (coarse, mix, fine)]
        ok = q[2] <= q[1] <= q[0] and ev[0] <= ev[1] <= ev[2]
        nums = (f"at εa = {pct(e_end)} %: q coarse/mixture/fine {kpa(q[0])}/{kpa(q[1])}/{kpa(q[2])} kPa,"
                f" εv {pct(ev[0])}/{pct(ev[1])}/{pct(ev[2])} %")
    else:
        ok, nums = None, ""
    claims.append(claim("The mixture lies between the all-coarse and the all-fine sample in q and εv.",
                        "7", nums, ok))
    # Fig. 9: Zm fine rises from ~3 %, Zm coarse falls
    if need(mix):
        b = mix.loading()
        early = b["ea"] <= 0.10
        k = int(np.argmin(np.where(early, b["zmf"], np.inf)))
        ea_min, zmf_min, zmf_end = float(b["ea"][k]), float(b["zmf"][k]), float(b["zmf"][-1])
        zmc_at, zmc_end = float(b["zmc"][k]), float(b["zmc"][-1])
        ok = 0.01 <= ea_min <= 0.06 and zmf_end > zmf_min and zmc_end < zmc_at
        nums = (f"Z_m fine lowest {f(zmf_min)} at εa = {pct(ea_min)} % (expected 1–6 %), "
                f"{f(zmf_end)} at the end; Z_m coarse {f(zmc_at)} → {f(zmc_end)}")
    else:
        ok, nums = None, ""
    claims.append(claim("In the mixture, Z_m of the fine contacts rises from εa ≈ 3 % while Z_m of "
                        "the coarse contacts falls.", "9", nums, ok))
    # initial anisotropy
    a0 = {r.label: (r.sample or {}).get("A") for r in (coarse, fine, mix)}
    have = [v for v in a0.values() if v is not None]
    ok = None if len(have) < 3 else all(0.02 <= v <= 0.05 for v in have)
    claims.append(claim("The fabric anisotropy after compaction is small, A = 0.02–0.05.", "7–9",
                        ", ".join(f"{k}: A = {f(v)}" for k, v in a0.items()), ok))
    return text, claims


def group_10(cfg, runs, runs_dir, level):
    rs = [runs[k] for k in cfg["groups"]["10"]["runs"]]      # ordered: smaller to larger F0, D0
    text = curve_rows(rs)
    rows = []
    for r in rs:
        s = r.sample or {}
        rows.append([r.label, pct(s.get("fine_fraction")), f(s.get("e"), ".3f"),
                     pct(r.t["nf"][-1] / (r.t["nc"][-1] + r.t["nf"][-1])) if r.ok else "–",
                     f(r.t["e"][-1], ".3f") if r.ok else "–", kpa(r.t["p"][-1]) if r.ok else "–"])
    text += "\n" + table_md(["run", "fine share before shearing (%)", "e0", "fine share at the end (%)",
                             "e at the end", "p' at the end (kPa)"], rows)
    claims = []
    ff = [(r.sample or {}).get("fine_fraction") for r in rs]
    ok = None if None in ff else bool(np.all(np.diff(ff) > 0))
    claims.append(claim("Larger F0 and D0 give more fine contacts (preparation).", "10",
                        "fine share before shearing " + " < ".join(pct(x) + " %" for x in ff if x is not None), ok))
    if need(*rs):
        e_end = min(r.t["ea"].max() for r in rs)
        ev = [r.at("ev", e_end) for r in rs]
        q = [r.at("q", e_end) for r in rs]
        spread = (max(q) - min(q)) / np.mean(q)
        e_fin = [float(r.t["e"][-1]) for r in rs]
        claims.append(claim("Larger F0 and D0 give a more dilative response.", "11",
                            f"εv at εa = {pct(e_end)} %: " + ", ".join(pct(x) + " %" for x in ev)
                            + " (decreasing expected)", bool(np.all(np.diff(ev) < 0))))
        claims.append(claim("F0 and D0 have little effect on q.", "11",
                            f"q at εa = {pct(e_end)} %: " + ", ".join(kpa(x) for x in q)
                            + f" kPa, spread {pct(spread)} % of the mean (≤ 15 % expected)", spread <= 0.15))
        claims.append(claim("The critical state line shifts up in the e–p' plane with more fine contacts.",
                            "11", "e at the end: " + ", ".join(f(x, ".3f") for x in e_fin)
                            + " (increasing expected)", bool(np.all(np.diff(e_fin) > 0))))
    else:
        for t, fg in (("Larger F0 and D0 give a more dilative response.", "11"),
                      ("F0 and D0 have little effect on q.", "11"),
                      ("The critical state line shifts up in the e–p' plane with more fine contacts.", "11")):
            claims.append(claim(t, fg, "", None))
    return text, claims


def group_13(cfg, runs, runs_dir, level):
    r37, r05 = (runs[k] for k in cfg["groups"]["13"]["runs"])
    text = curve_rows([r37, r05])
    claims = []
    if need(r37, r05):
        emax = min(r37.t["ea"].max(), r05.t["ea"].max())
        grid = np.linspace(0.02, emax, 200)
        rel = np.array([abs(r37.at("q", e) - r05.at("q", e)) / abs(r37.at("q", e)) for e in grid])
        early = rel[grid <= 0.25].max() if (grid <= 0.25).any() else math.nan
        late = rel[grid > 0.25].max() if (grid > 0.25).any() else math.nan
        ok = None if not math.isfinite(late) else bool(early <= 0.05 < late)
        nums = (f"largest relative difference of q: {pct(early)} % for εa ≤ 25 %, "
                f"{pct(late)} % beyond (test to {pct(emax)} %; ≤ 5 % then > 5 % expected)")
        claims.append(claim("μ_r of the fine contacts (0.37 vs 0.05) matters for q only beyond "
                            "εa ≈ 25 %.", "13", nums, ok))
        rows = []
        oks = []
        for r in (r37, r05):
            a, af, ac = (float(r.t[c][-1]) for c in ("a", "af", "ac"))
            rows.append(f"{r.label}: A {f(a)}, A_fine {f(af)}, A_coarse {f(ac)} at εa = {pct(r.t['ea'][-1])} %")
            oks.append(abs(af - a) <= 0.15 * abs(a) and r.t["ea"].max() >= 0.45)
        claims.append(claim("At εa = 50 % the fabric anisotropy of the fine contacts is close to the "
                            "total one.", "14", "; ".join(rows) + " (|A_fine − A| ≤ 15 % of A at 50 %)",
                            all(oks)))
    else:
        claims.append(claim("μ_r of the fine contacts (0.37 vs 0.05) matters for q only beyond "
                            "εa ≈ 25 %.", "13", "", None))
        claims.append(claim("At εa = 50 % the fabric anisotropy of the fine contacts is close to the "
                            "total one.", "14", "", None))
    return text, claims


def yield_stress(r: Run, col: str = "p") -> float:
    """Apparent pre-consolidation stress of the loading branch (e–log ``col``, the paper's
    Fig. 15 axis p'): intersection of the lines through the first and the last quarter (in
    log ``col``) of the branch up to the largest σ'v."""
    t = r.t
    k = int(np.argmax(t["szz"]))
    x, y = np.log10(t[col][1:k + 1]), t["e"][1:k + 1]
    lo, hi = x.min(), x.max()
    a = x <= lo + 0.25 * (hi - lo)
    b = x >= hi - 0.25 * (hi - lo)
    if a.sum() < 2 or b.sum() < 2:
        return math.nan
    s1, c1 = np.polyfit(x[a], y[a], 1)
    s2, c2 = np.polyfit(x[b], y[b], 1)
    if abs(s1 - s2) < 1e-12:
        return math.nan
    pc = float(10 ** ((c2 - c1) / (s1 - s2)))
    return pc if 10 ** lo <= pc <= 10 ** hi else math.nan      # no knee within the loading


def group_15(cfg, runs, runs_dir, level):
    rs = [runs[k] for k in cfg["groups"]["15"]["runs"]]
    rows, ocr, k0s = [], {}, {}
    for r in rs:
        if not r.ok:
            rows.append([r.label] + ["not run"] * 7)
            continue
        t = r.t
        k = int(np.argmax(t["szz"]))
        pc = yield_stress(r)
        ocr[r.label] = (pc / t["p"][1], float(t["e"][0]))
        k0_nc, k0_end = float(t["k0"][k]), float(t["k0"][-1])
        ocr_end = float(t["szz"][k] / t["szz"][-1])
        k0s[r.label] = (k0_nc, k0_end, ocr_end)
        rows.append([r.label, f(t["e"][0], ".3f"), kpa(t["p"][k]), kpa(t["szz"][k]), kpa(pc),
                     f(ocr[r.label][0]), f(k0_nc, ".3f"),
                     f"{f(k0_end, '.3f')} (OCR {f(ocr_end)}, σ'v {kpa(t['szz'][-1])} kPa)"])
    text = table_md(["run", "e0", "largest p' (kPa)", "largest σ'v (kPa)",
                     "apparent p'c (kPa, e–log p')", "OCR = p'c/p'0",
                     "K0 = σ'h/σ'v at the largest σ'v (normally consolidated)",
                     "K0 after unloading to p0 (over-consolidated)"], rows)
    claims = []
    if len(ocr) == len(rs) == 2:
        (o1, e1), (o2, e2) = ocr.values()
        dense_ocr, loose_ocr = (o1, o2) if e1 < e2 else (o2, o1)
        claims.append(claim("The over-consolidation ratio grows as the initial void ratio falls.", "15",
                            f"OCR = p'c/p'0 {f(dense_ocr)} (denser, e0 {f(min(e1, e2), '.3f')}) vs "
                            f"{f(loose_ocr)} (looser, e0 {f(max(e1, e2), '.3f')})",
                            bool(dense_ocr > loose_ocr)))
        claims.append(claim("K0 is higher when over-consolidated (after unloading) than normally "
                            "consolidated (at the largest load).", "15",
                            "; ".join(f"{k}: K0 {f(a, '.3f')} at the largest σ'v, {f(b, '.3f')} after "
                                      f"unloading (OCR {f(c)})" for k, (a, b, c) in k0s.items()),
                            all(b > a for a, b, _ in k0s.values())))
    else:
        claims.append(claim("The over-consolidation ratio grows as the initial void ratio falls.", "15", "", None))
        claims.append(claim("K0 is higher when over-consolidated (after unloading) than normally "
                            "consolidated (at the largest load).", "15", "", None))
    return text, claims


def group_16(cfg, runs, runs_dir, level):
    rs = [runs[k] for k in cfg["groups"]["16"]["runs"]]
    text = curve_rows(rs)
    if need(*rs):
        on = [dilation_onset(r) for r in rs]
        ok = all(0.10 <= e <= 0.18 for e, _, _ in on)
        nums = ", ".join(f"{r.label}: largest contraction at εa = {pct(e)} % (εv {pct(v)} %)"
                         for r, (e, v, _) in zip(rs, on)) + " (10–18 % expected; test to 20 %)"
    else:
        ok, nums = None, ""
    return text, [claim("Drained at e = 0.71: the samples contract continuously up to εa ≈ 14 %.",
                        "16", nums, ok)]


def group_17(cfg, runs, runs_dir, level):
    rs = [runs[k] for k in cfg["groups"]["17"]["runs"]]
    rows, ms = [], []
    for r in rs:
        if not r.ok:
            rows.append([r.label] + ["not run"] * 4)
            continue
        t = r.t
        m = float(t["q"][-1] / t["p"][-1])
        ms.append(m)
        rows.append([r.label, f(t["e"][0], ".3f"), kpa(t["p"][-1]), kpa(t["q"][-1]), f(m, ".3f")])
    text = table_md(["run", "e", "p' at the end (kPa)", "q at the end (kPa)", "M = q/p'"], rows)
    if len(ms) == len(rs):
        spread = (max(ms) - min(ms)) / np.mean(ms)
        ok, nums = bool(spread <= 0.10), f"M from {f(min(ms), '.3f')} to {f(max(ms), '.3f')}: spread {pct(spread)} % of the mean (≤ 10 % expected)"
    else:
        ok, nums = None, ""
    return text, [claim("The end states of the undrained tests share one strength envelope M = q/p'.",
                        "17–18", nums, ok)]


def group_19(cfg, runs, runs_dir, level):
    rs = [runs[k] for k in cfg["groups"]["19"]["runs"]]      # increasing amplitude
    rows, ends, shapes, more = [], [], [], []
    for r in rs:
        if not r.ok:
            rows.append([r.label] + ["not run"] * 4)
            continue
        t = r.t
        n = float(t["cycle"].max())
        p0 = float(t["p"][0])
        pn = lambda c: float(np.interp(c, t["cycle"], t["p"]))   # noqa: E731
        first, last = p0 - pn(0.2 * n), pn(0.8 * n) - pn(n)
        ends.append(pn(n) / p0)
        shapes.append(first > last)
        more.append(pn(n) < pn(0.5 * n))
        rows.append([r.label, f(n, ".2f"), f(pn(0.5 * n) / p0, ".3f"), f(pn(n) / p0, ".3f"),
                     f"{kpa(first)} / {kpa(last)}"])
    text = table_md(["run", "cycles", "p'/p0 at half", "p'/p0 at the end",
                     "p' drop in the first / last 20 % of the cycles (kPa)"], rows)
    claims = []
    full = len(ends) == len(rs)
    claims.append(claim("More degradation with a larger amplitude.", "19",
                        "p'/p0 at the end: " + ", ".join(f(x, ".3f") for x in ends) + " (decreasing expected)",
                        bool(np.all(np.diff(ends) < 0)) if full else None))
    claims.append(claim("More degradation with more cycles.", "19–20", "table: p'/p0 at half vs at the end",
                        all(more) if full else None))
    claims.append(claim("p' falls fast in the first cycles, then slower.", "19–20",
                        "table: drop in the first vs the last 20 % of the cycles", all(shapes) if full else None))
    return text, claims


GROUPS = {"5": group_5, "7": group_7, "10": group_10, "13": group_13, "15": group_15,
          "16": group_16, "17": group_17, "19": group_19}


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
        runs[lv] = Run(c["run"], cfg, Path(f"runs/{cfg['levels'][lv]['preset']}"), lv)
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
def figure_lines(out_dir: Path, group: str, report_dir: Path) -> list[str]:
    lst = out_dir / f"fig{group}" / "figures.txt"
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


def section(cfg: dict, level: str, group: str, report_dir: Path) -> str:
    lv = cfg["levels"][level]
    runs_dir = Path(f"runs/{lv['preset']}")
    g = cfg["groups"][group]
    runs = {k: Run(k, cfg, runs_dir, level) for k in g["runs"]}
    text, claims = GROUPS[group](cfg, runs, runs_dir, level)
    samples = sorted({r.sample_key for r in runs.values()} | set(g.get("samples", [])))
    prov = provenance([r.dir / "summary.json" for r in runs.values()]
                      + [runs_dir / "samples" / f"{s}.json" for s in samples])
    inertial = lv.get("inertial") or next((r.summary["inertial_target"] for r in runs.values()
                                            if r.ok and "inertial_target" in r.summary), "–")
    out = [f"## {g['title']}", "",
           f"Level `{level}` (preset {lv['preset']}, I = {inertial}); "
           f"runs finished {prov['runs']} at commit {prov['run_commits']}; section written "
           f"{prov['written']} at commit {prov['commit']} on {prov['machine']}.", "",
           "**Figures**", ""]
    out += figure_lines(Path(lv["out"]), group, report_dir) + [""]
    out += ["**Claims**", "", table_md(["paper", "claim (our words)", "measured", "verdict"],
                                       [[f"Fig. {c['fig']}", c["text"], c["numbers"] or "–",
                                         f"**{c['verdict']}**"] for c in claims])]
    # what the workflow's config says differs from the paper for this group (samples that
    # cannot be made, choices the paper leaves open): next to the verdicts it qualifies
    if g.get("notes"):
        out += ["", "**What differs from the paper, and what was investigated**", ""]
        out += [f"- {n}" for n in g["notes"]]
    out += ["", "**Numbers**", "", text]
    timing = []
    for s in samples:
        sec = sample_seconds(runs_dir, s)
        timing.append([f"sample {s}", f(sec / 60, ".1f") if sec else "–"])
    for r in runs.values():
        timing.append([f"{r.deck} {r.key}", f(r.seconds / 60, ".1f") if r.seconds else "–"])
    out += ["**Wall time** (LAMMPS, minutes)", "", table_md(["job", "minutes"], timing)]
    return "\n".join(out)


def assemble(cfg: dict, level: str, out: Path) -> str:
    lv = cfg["levels"][level]
    secdir = Path(lv["out"]) / "sections"
    parts = [f"# Validation report: tropdem against the paper (level `{level}`)", "",
             "Written by `validation/report.py` from the workflow's runs (`make paper LEVEL="
             f"{level}`, workflow/Snakefile, workflow/config.yaml). Each section has the date, "
             "commit and machine of its own runs. The claims are those of docs/model.md §9; "
             "verdicts are computed from the measured numbers: reproduced / not reproduced / "
             "not run.", ""]
    if lv["preset"] == "quick":
        parts += ["**Quick level**: the decks' quick preset (400 spheres, D_max/D_min = 4, short "
                  "paths, no calibration): it exercises the workflow and this report; its verdicts "
                  "say nothing about the paper.", ""]
    parts += [f"| figure group | verdicts | commits changing {' or '.join(f'`{w}/`' for w in WATCHED)} "
              "(not *.md) since its runs |", "|---|---|---|"]
    bodies = []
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
            verdicts = re.findall(r"\*\*(reproduced|not reproduced|not run)\*\*", body)
            summary = ", ".join(f"{verdicts.count(v)} {v}" for v in (REPRODUCED, NOT_REPRODUCED, NOT_RUN)
                                if verdicts.count(v))
            bodies.append(body)
            newer = since(body)
        else:
            summary, newer = NOT_RUN, "–"
            bodies.append(f"## {g['title']}\n\nnot run (`make paper LEVEL={level} FIG={key}`)\n")
        parts.append(f"| {g['title']} | {summary} | {newer} |")
        cmp = cfg.get("compare_levels", {})
        if key == cmp.get("group") and level in (cmp.get("reference"), cmp.get("cheap")):
            p = secdir / "levels.md"
            body = p.read_text() if p.is_file() else (
                f"## {levels_title(cfg)}\n\nnot run (`make paper LEVEL={level} FIG=levels`)\n")
            bodies.append(body)
            there = "not run" not in body
            parts.append(f"| {levels_title(cfg)} | {'measured' if there else NOT_RUN} | "
                         f"{since(body) if there else '–'} |")
    if changed:
        parts += ["", "Commits that changed the decks or the plugin after some section's runs, "
                  "newest first (those sections' numbers predate them; `git show HASH`):", ""]
        parts += [f"- {h} {short(git('log', '-1', '--format=%cs %s', h))}" for h in history if h in changed]
    return "\n".join(parts) + "\n\n" + "\n".join(bodies)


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
    args = ap.parse_args(argv)
    # the workflow passes its config (config.yaml with the command line's overrides) this way
    env = os.environ.get("TROPDEM_WORKFLOW_CONFIG")
    cfg = json.loads(env) if env else yaml.safe_load(args.config.read_text())
    if args.level not in cfg["levels"]:
        print(f"ERROR: --level {args.level}: unknown level (expected one of {', '.join(cfg['levels'])})",
              file=sys.stderr)
        return 2
    report_dir = Path(cfg["levels"][args.level]["out"])
    if args.cmd == "section":
        if args.group not in GROUPS or args.group not in cfg["groups"]:
            print(f"ERROR: --group {args.group}: unknown figure group (expected one of "
                  f"{', '.join(cfg['groups'])})", file=sys.stderr)
            return 2
        text = section(cfg, args.level, args.group, report_dir)
    elif args.cmd == "levels":
        text = levels_section(cfg)
    else:
        text = assemble(cfg, args.level, args.out)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(args.out.name + ".tmp")
    tmp.write_text(text)
    tmp.replace(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
