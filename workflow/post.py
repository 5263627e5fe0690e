"""The workflow's one call site of tropdem-post: the figures of a figure group.

    python workflow/post.py figures --group G --out DIR [--plot KIND ...] [--network]
                            RUNDIR=LABEL [RUNDIR=LABEL ...]

Everything computed or drawn is tropdem-post's report pipeline (``tropdem-post report``,
postprocess/tropdem_post/report.py): each run's merged table (``RUNDIR/table.csv``: thermo rows
and dump frames, the same as the workflow's rule table writes), the figures of its test kind, the force network of its last frame, the
comparison figures of the runs (plots.compare, one colour per run) and ``DIR/README.md`` with
the key numbers. This file only picks the group's figures out of what the report made and
lists them in ``DIR/figures.txt``: one line per figure, ``path<TAB>what``, or
``MISSING<TAB>kind: why``. A run without contacts of one phase (all coarse, all fine) is drawn
with the phases it has; the line says which are absent.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tropdem_post.errors import InputError
from tropdem_post.plots import absent_phases, file_stem
from tropdem_post.report import make_report


def _absent_text(kind: str, runs) -> str:
    """'; no fine contacts in all coarse, ...' for the runs of a pure phase, else ''."""
    parts = [f"no {' or '.join(gone)} contacts in {r.label}"
             for r in runs if (gone := absent_phases(kind, r.table))]
    return f" ({'; '.join(parts)})" if parts else ""


def figures(group: str, out: Path, plots: list[str], network: bool,
            runs: list[tuple[Path, str]]) -> int:
    """The group's figures; DIR/figures.txt lists each figure (path, what) or why it is missing."""
    out.mkdir(parents=True, exist_ok=True)
    labels = [label for _, label in runs]
    try:
        rep = make_report([d for d, _ in runs], out, labels=labels,
                          title=f"Figure group {group}: tropdem-post report")
    except InputError as exc:
        why = f"tropdem-post report: {exc}"
        (out / "figures.txt").write_text("".join(f"MISSING\t{k}: {why}\n" for k in plots))
        return 0
    made = {p.name: p for p, _ in rep.comparisons}
    for r in rep.runs:
        made.update((p.name, p) for p, _ in r.files)
    lines = []
    for kind in plots:
        stem = file_stem(kind.removeprefix("cyclic-"))
        if len(rep.runs) > 1:
            kinds = {r.run.kind for r in rep.runs}
            names = [f"compare_{t}_{file_stem(kind)}.png" for t in kinds]
        else:
            names = [f"{rep.runs[0].run.name}_{stem}.png"]
        found = [made[n] for n in names if n in made]
        if found:
            lines += [f"{p}\t{kind}: {', '.join(labels)}{_absent_text(kind, rep.runs)}"
                      for p in found]
        else:
            lines.append(f"MISSING\t{kind}: not drawn by tropdem-post report (no data for it "
                         f"in every run: {', '.join(labels)})")
    if network:
        for r in rep.runs:
            p = made.get(f"{r.run.name}_network.png")
            lines.append(f"{p}\tforce network at the end: {r.label}" if p else
                         f"MISSING\tforce network {r.label}: no particle and contact dumps")
    (out / "figures.txt").write_text("".join(ln + "\n" for ln in lines))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="workflow/post.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("figures")
    f.add_argument("--group", required=True)
    f.add_argument("--out", type=Path, required=True)
    f.add_argument("--plot", action="append", default=[])
    f.add_argument("--network", action="store_true")
    f.add_argument("runs", nargs="*", metavar="RUNDIR=LABEL")
    args = ap.parse_args(argv)
    runs = []
    for item in args.runs:
        if "=" not in item:
            ap.error(f"{item}: expected RUNDIR=LABEL")
        d, label = item.split("=", 1)
        runs.append((Path(d), label))
    return figures(args.group, args.out, args.plot, args.network, runs)


if __name__ == "__main__":
    sys.exit(main())
