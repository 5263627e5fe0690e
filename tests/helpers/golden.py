"""The decks' recorded thermo rows (tests/data/golden/): every deck on the quick preset, both
cells, 1 and 2 MPI ranks, uninterrupted and killed after a checkpoint then resumed. The rows
were written by the decks of commit d272220 (before the test path moved into the plugin,
issue 22); tests/decks/test_golden_rows.py runs the current decks and compares their rows with
them to the printed digits.

    .venv/bin/python -m tests.helpers.golden write [CASE ...]   (re)record the rows (all or some)
    .venv/bin/python -m tests.helpers.golden list               the case names

A case is DECK.CELL.npN (uninterrupted) or DECK.CELL.npN.resumed: the uninterrupted run's
folder as a kill right after its checkpoint of step RESUME_AT[DECK] leaves it (later
checkpoints and the summary removed), continued with -var resume yes on the same ranks. The
lab decks use the sample prepared on 1 rank in their cell (the deck prepares it when missing);
prepare.CELL.npN records the preparation's own thermo rows (its screen output) on N ranks.
Kept rows: about ROWS of each run (every k-th row, the last row, and for a resumed run its
first three rows after the checkpoint), all columns as printed.
"""
from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from .decks_helpers import DECKS, deck_cmd
from .lmprun import engine_env

GOLDEN = Path(__file__).resolve().parents[1] / "data" / "golden"
LAB = ("triaxial_drained", "triaxial_undrained", "cyclic", "oedometer")
CELLS = ("walls", "periodic")
# the checkpoint a resumed case continues from (ckpt_every 2000 on the quick preset): the
# drained test inside its unloading leg (steps 3756-4589 in the wall cell), the cyclic test in
# its fourth leg, the oedometer in its unloading leg (22305-33306)
RESUME_AT = {"triaxial_drained": 4000, "triaxial_undrained": 8000, "cyclic": 6000,
             "oedometer": 24000}
ROWS = 24
ENV = {"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}


def cases() -> list[str]:
    out = [f"prepare.{c}.np{n}" for c in CELLS for n in (1, 2)]
    for d in LAB:
        for c in CELLS:
            if d == "oedometer" and c == "periodic":      # the oedometer needs rigid walls
                continue
            for n in (1, 2):
                out += [f"{d}.{c}.np{n}", f"{d}.{c}.np{n}.resumed"]
    return out


def parse(case: str) -> tuple[str, str, int, bool]:
    parts = case.split(".")
    return parts[0], parts[1], int(parts[2][2:]), parts[-1] == "resumed"


def _run(deck, runs, nprocs, **variables):
    proc = subprocess.run(deck_cmd(deck, runs, nprocs, **variables), cwd=runs.parent,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=900, env=engine_env(dict(ENV)))
    if proc.returncode != 0:
        raise RuntimeError(f"{deck} {variables} on {nprocs} ranks exited {proc.returncode}:\n"
                           f"{proc.stdout[-3000:]}")
    return proc


def killed_after(src: Path, dst: Path, ckpt_step: int) -> None:
    """``dst``: the finished run folder ``src`` as a kill right after its checkpoint of step
    ``ckpt_step`` leaves it (no later checkpoint, no summary; an include file the deck wrote
    after that step, such as the oedometer's reversal.in of d272220, removed)."""
    shutil.copytree(src, dst)
    (dst / "summary.json").unlink()
    for ckpt in dst.glob("ckpt.*.restart"):
        if int(ckpt.name.split(".")[1]) > ckpt_step:
            ckpt.unlink()
    for f in dst.glob("*.in"):
        words = f.read_text().split()
        if words[:3] == ["variable", "t_rev", "equal"]:
            dt = json.loads((src / "summary.json").read_text())["dt"]
            if float(words[3]) > ckpt_step * dt:
                f.unlink()


def screen_rows(text: str) -> list[str]:
    """The thermo rows of every run section on screen ('Step ...' header to 'Loop time')."""
    rows, inside = [], False
    for ln in text.splitlines():
        words = ln.split()
        if words[:1] == ["Step"]:
            inside = True
            rows.append("# " + " ".join(words))
        elif ln.startswith("Loop time"):
            inside = False
        elif inside and words and words[0].lstrip("-").isdigit():
            rows.append(" ".join(words))
    return rows


def thermo_rows(path: Path) -> tuple[str, list[str]]:
    lines = [ln for ln in Path(path).read_text().splitlines() if ln.strip()]
    return lines[0], [ln for ln in lines[1:] if not ln.startswith("#")]


def keep(rows: list[str], after: int | None = None) -> list[str]:
    """About ROWS of ``rows`` (thermo.txt rows, step first): every k-th, the last, and with
    ``after`` only rows past that step, the first three of them always."""
    if after is not None:
        rows = [r for r in rows if int(r.split()[0]) > after]
    k = max(1, math.ceil(len(rows) / ROWS))
    picked = {i for i in range(0, len(rows), k)} | {len(rows) - 1}
    if after is not None:
        picked |= set(range(min(3, len(rows))))
    return [rows[i] for i in sorted(picked)]


def run_case(case: str, work: Path, decks: Path = DECKS) -> list[str]:
    """The kept rows of ``case`` run now with the decks in ``decks`` (header line first).
    ``work``: a scratch folder (samples are shared between the cases run in it)."""
    deck, cell, nprocs, resumed = parse(case)
    from . import decks_helpers
    saved = decks_helpers.DECKS
    decks_helpers.DECKS = Path(decks)
    try:
        if deck == "prepare":
            runs = work / f"prep{nprocs}" / "runs"
            runs.mkdir(parents=True, exist_ok=True)
            proc = _run("prepare", runs, nprocs, cell=cell, overwrite="yes")
            return screen_rows(proc.stdout)
        runs = work / "lab" / "runs"
        runs.mkdir(parents=True, exist_ok=True)
        if not list((runs / "samples").glob(f"quick_*_{cell}_*.restart")):
            _run("prepare", runs, 1, cell=cell)           # the sample: prepared on 1 rank
        whole = f"{deck}_{cell}_np{nprocs}"
        if not (runs / whole / "summary.json").exists():
            shutil.rmtree(runs / whole, ignore_errors=True)
            # every checkpoint kept: a resumed case continues from an early one
            _run(deck, runs, nprocs, cell=cell, name=whole, ckpt_keep=0)
        header, rows = thermo_rows(runs / whole / "thermo.txt")
        if not resumed:
            return [header] + keep(rows)
        name = whole + "_resumed"
        shutil.rmtree(runs / name, ignore_errors=True)
        killed_after(runs / whole, runs / name, RESUME_AT[deck])
        proc = _run(deck, runs, nprocs, cell=cell, name=name, resume="yes", ckpt_keep=0)
        if f"(step {RESUME_AT[deck]})" not in proc.stdout:
            raise RuntimeError(f"{case}: did not resume from step {RESUME_AT[deck]}")
        header, rows = thermo_rows(runs / name / "thermo.txt")
        return [header] + keep(rows, after=RESUME_AT[deck])
    finally:
        decks_helpers.DECKS = saved


def golden_file(case: str) -> Path:
    return GOLDEN / f"{case}.txt"


# the columns compared within a bound (strains, stresses, void ratio, cycle count)
BOUNDED = ("ea", "ev", "sxx", "syy", "szz", "p", "q", "e", "ex", "ey", "cycle")


def table(rows: list[str]) -> dict[int, dict[str, float]]:
    """Kept rows (header first) as {step: {column: value}} (the first row of a step)."""
    names = rows[0].lstrip("#").split()
    out = {}
    for r in rows[1:]:
        if r.startswith("#"):
            continue
        w = r.split()
        out.setdefault(int(w[0]), {n: float(v) for n, v in zip(names, w)})
    return out


def deviation(got: list[str], want: list[str]) -> dict[str, float]:
    """The largest |got - want| of each BOUNDED column over the steps both have."""
    a, b = table(got), table(want)
    common = sorted(set(a) & set(b))
    return {c: max((abs(a[s][c] - b[s][c]) for s in common), default=0.0) for c in BOUNDED}


def exact_rows(got: list[str], want: list[str]) -> int:
    """How many of the recorded rows, from the first, ``got`` has to the printed digits (in
    the recorded columns)."""
    names, keep = got[0].lstrip("#").split(), want[0].lstrip("#").split()
    rows = {}
    for r in got[1:]:
        if not r.startswith("#"):
            w = dict(zip(names, r.split()))
            rows.setdefault(w[keep[0]], " ".join(w[c] for c in keep))
    n = 0
    for r in want[1:]:
        if rows.get(r.split()[0]) != r:
            break
        n += 1
    return n


def rank_spread(case: str) -> tuple[dict[str, float], int]:
    """What another rank count changes in the records of ``case``'s deck and cell (np1
    against np2, uninterrupted and resumed): the larger deviation of each column and the
    larger difference of the last steps."""
    base = case.replace(".resumed", "").replace(".np2", ".np1")
    spread, end = {c: 0.0 for c in BOUNDED}, 0
    for kind in (base, base + ".resumed"):
        one, two = (golden_file(kind.replace(".np1", f".np{n}")).read_text().splitlines()
                    for n in (1, 2))
        dev = deviation(one, two)
        spread = {c: max(spread[c], dev[c]) for c in BOUNDED}
        end = max(end, abs(int(one[-1].split()[0]) - int(two[-1].split()[0])))
    return spread, end


def write(selected: list[str]) -> None:
    GOLDEN.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        for case in selected:
            rows = run_case(case, Path(tmp))
            golden_file(case).write_text("\n".join(rows) + "\n")
            print(f"{case}: {len(rows) - 1} rows", flush=True)


if __name__ == "__main__":
    what = sys.argv[1:2] or ["list"]
    if what[0] == "list":
        print("\n".join(cases()))
    elif what[0] == "write":
        chosen = sys.argv[2:] or cases()
        unknown = set(chosen) - set(cases())
        if unknown:
            sys.exit(f"unknown cases: {sorted(unknown)}")
        write(chosen)
    else:
        sys.exit(__doc__)
