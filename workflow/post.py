"""The workflow's one call site of tropdem-post: the figures of a figure group.

    python workflow/post.py figures --group G --out DIR --shown SHOWN [--plot KIND ...]
                            [--network] [--sample-plot X,Y --sample JSON=KEY ...]
                            RUNDIR=LABEL [RUNDIR=LABEL ...]

A LABEL given more than once names the same run on several seeds (its first RUNDIR is the
config's first seed). Everything computed per run is tropdem-post's report pipeline
(``tropdem-post report``, postprocess/tropdem_post/report.py) on the first seed's runs: each
run's merged table (``RUNDIR/table.csv``: thermo rows and dump frames, the same as the
workflow's rule table writes), the figures of its test kind, the force network of its last
frame, the comparison figures of the runs (plots.compare, one colour per run) and
``DIR/README.md`` with the key numbers — all of it under DIR, which ``make paper`` remakes and
git does not keep.

The figures the report shows are written to SHOWN (the one folder of a group's figures that
is committed): for a run on several seeds, each curve figure is the seeds' band (:func:`band`,
:func:`band_figure`: the mean over the seeds and their min–max band, each seed's own curve
thin); the figures coloured by cycle and the force networks are those of the first seed,
copied. ``SHOWN/figures.txt`` lists them: one line per figure, ``path<TAB>what``, or
``MISSING<TAB>kind: why``. A run without contacts of one phase (all coarse, all fine) is drawn
with the phases it has; the line says which are absent.

``--sample-plot X,Y``: a figure of the prepared samples (their .json, ``--sample JSON=KEY``, a
KEY given once per seed): Y against X of each sample (Fig. 5: the fine share of the contacts
against the overlapping pairs), the mean over the seeds with their min–max band
(:func:`sample_band`) and each seed's points.
"""
from __future__ import annotations

import argparse
import json
import shutil
import sys
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from tropdem_post.errors import InputError
from tropdem_post.figstyle import PHASE_LINES, SIZE, paper_style, save_figure
from tropdem_post.plots import (LABELS, PANELS, PHASE_TEXT, absent_phases, file_stem,
                                phase_absent, plain_log_ticks)
from tropdem_post.report import make_report
from tropdem_post.tables import read_table

# the test's own progress: a panel over εa or over the cycles is banded along its x; a panel
# over another quantity (q–p′, e–log p′) is averaged at equal εa
CONTROLS = ("ea", "n_cycles")
BAND_POINTS = 300


def _absent_text(kind: str, tables: list[tuple[str, object]]) -> str:
    """'; no fine contacts in all coarse, ...' for the runs of a pure phase, else ''."""
    parts = [f"no {' or '.join(gone)} contacts in {label}"
             for label, table in tables if (gone := absent_phases(kind, table))]
    return f" ({'; '.join(parts)})" if parts else ""


# ----------------------------------------------------------------------------- seed bands
def branch(c: np.ndarray, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The rows where the control c reaches a new maximum (the loading branch: unload–reload
    loops left out), finite in c, x and y, c strictly increasing (a repeated c keeps its
    first row)."""
    ok = np.isfinite(c) & np.isfinite(x) & np.isfinite(y)
    c, x, y = c[ok], x[ok], y[ok]
    if not c.size:
        return c, x, y
    keep = c >= np.maximum.accumulate(c)
    c, x, y = c[keep], x[keep], y[keep]
    _, first = np.unique(c, return_index=True)
    return c[first], x[first], y[first]


def band(curves: list[tuple[np.ndarray, np.ndarray, np.ndarray]], n: int = BAND_POINTS) -> dict | None:
    """The seeds' mean and spread of one curve: curves = [(control, x, y)] per seed.

    On the loading branch of each (:func:`branch`), x and y are interpolated at n values of the
    control between the largest first and the smallest last control value of the seeds (the
    range every seed reached). Returns grid (the control), x (mean x: the grid itself when x is
    the control), y (mean y), lo, hi (min and max of y over the seeds), sd (sample standard
    deviation of y, nan for one seed), seeds (their number); None when no seed has two rows or
    the seeds share no range."""
    bs = [b for b in (branch(*c) for c in curves) if b[0].size >= 2]
    if not bs:
        return None
    start, stop = max(b[0][0] for b in bs), min(b[0][-1] for b in bs)
    if not stop > start:
        return None
    grid = np.linspace(start, stop, n)
    xs = np.array([np.interp(grid, c, x) for c, x, _ in bs])
    ys = np.array([np.interp(grid, c, y) for c, _, y in bs])
    return {"grid": grid, "x": xs.mean(axis=0), "y": ys.mean(axis=0), "lo": ys.min(axis=0),
            "hi": ys.max(axis=0), "sd": ys.std(axis=0, ddof=1) if len(bs) > 1 else np.full(n, np.nan),
            "seeds": len(bs)}


def _column(df, names) -> str | None:
    """The first of the column alternatives that the table has data in."""
    return next((c for c in names if c in df.columns and df[c].notna().any()), None)


def _arr(df, name: str) -> np.ndarray:
    return df[name].to_numpy(dtype=float)


def band_figure(kind: str, runs: dict[str, list]) -> tuple[Figure, int]:
    """Panel kind ``kind`` (tropdem_post.plots.PANELS: its x, phases, units) of several runs,
    each on several seeds (runs: label -> the seeds' tables): per run and phase, the mean over
    the seeds (thick), their min–max band (shaded; when the x axis is the test's control, εa or
    the cycles) and each seed's own curve (thin). Returns the figure and the fewest seeds of a
    run drawn. InputError when a run has no data for the panel."""
    panel = PANELS[kind]
    control = panel.x if panel.x in CONTROLS else "ea"
    along = panel.x == control
    fewest = None
    with paper_style():
        fig = Figure(figsize=(SIZE[0] + 1.4, SIZE[1]), layout="constrained")
        ax = fig.subplots()
        handles = []
        for k, (label, tables) in enumerate(runs.items()):
            colour = f"C{k}"
            drawn = 0
            phases = [ph for ph in panel.ys if not (len(panel.ys) > 1 and all(
                phase_absent(t, ph) for t in tables))]
            for phase in phases:
                curves = []
                for t in tables:
                    name = _column(t, panel.ys[phase])
                    if name is None or control not in t.columns:
                        continue
                    c, x, y = _arr(t, control), _arr(t, panel.x), _arr(t, name)
                    curves.append((c, x, y))
                    ok = np.isfinite(x) & np.isfinite(y) & (x > 0 if panel.logx else True)
                    ax.plot(x[ok] * panel.sx, y[ok] * panel.sy, color=colour, linewidth=0.5,
                            alpha=0.35, linestyle=PHASE_LINES[phase], label="_seed")
                b = band(curves)
                if b is None:
                    continue
                drawn += 1
                fewest = b["seeds"] if fewest is None else min(fewest, b["seeds"])
                if along:
                    ax.fill_between(b["grid"] * panel.sx, b["lo"] * panel.sy, b["hi"] * panel.sy,
                                    color=colour, alpha=0.2, linewidth=0, label="_band")
                ax.plot(b["x"] * panel.sx, b["y"] * panel.sy, color=colour, linewidth=1.4,
                        linestyle=PHASE_LINES[phase], label="_mean")
            if not drawn:
                raise InputError(label, f"no seed's table has data for {kind} "
                                 f"({panel.x} and {' or '.join(a for v in panel.ys.values() for a in v)})")
            gone = [ph for ph in panel.ys if ph not in phases]
            none = f", no {' or '.join(gone)} contacts" if gone else ""
            handles.append(Line2D([], [], color=colour, label=f"{label} ({len(tables)} seeds{none})"))
        if len(panel.ys) > 1:
            handles += [Line2D([], [], color="0.3", linestyle=PHASE_LINES[ph],
                               label=f"{PHASE_TEXT[ph]} contacts") for ph in panel.ys]
        handles.append(Line2D([], [], color="0.3", linewidth=0.5, alpha=0.5, label="each seed"))
        ax.set_xlabel(LABELS[panel.x])
        ax.set_ylabel(panel.ylabel)
        if panel.logx:
            ax.set_xscale("log")
            plain_log_ticks(ax.xaxis)
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    return fig, fewest or 0


def band_text(kind: str, seeds: int) -> str:
    """What a band figure shows (its line in figures.txt; the report's section says the rest)."""
    if PANELS[kind].x in CONTROLS:
        return f"mean and min–max band over {seeds} seeds"
    return f"mean path at equal εa over {seeds} seeds (no band: x is not the test's control)"


# the prepared samples' numbers (the sample .json that decks/prepare.in writes): label, scale
SAMPLE_AXES = {"overlaps": ("Overlapping pairs at generation", 1.0),
               "fine_fraction": ("Fine share of the contacts (%)", 100.0),
               "e": ("Void ratio e", 1.0), "A": ("Fabric anisotropy A", 1.0)}


def sample_band(points: dict[str, list[tuple[float, float]]]) -> dict:
    """points: sample key -> (x, y) on each seed. Per key the mean x, the mean y, the min and
    max of y and the number of seeds, ordered by the mean x."""
    rows = sorted((float(np.mean([x for x, _ in v])), float(np.mean([y for _, y in v])),
                   min(y for _, y in v), max(y for _, y in v), len(v)) for v in points.values() if v)
    cols = np.array(rows, dtype=float).reshape(-1, 5).T
    return {"x": cols[0], "y": cols[1], "lo": cols[2], "hi": cols[3], "seeds": cols[4].astype(int)}


def sample_figure(xname: str, yname: str, samples: dict[str, list[dict]]) -> tuple[Figure, int]:
    """Y against X of the samples (samples: key -> the seeds' .json): the mean over the seeds
    (line and dots), their min–max band (shaded) and each seed's point (small). Returns the
    figure and the fewest seeds of a sample."""
    for name in (xname, yname):
        if name not in SAMPLE_AXES:
            raise InputError(None, f"--sample-plot {xname},{yname}: {name} is not one of "
                             f"{', '.join(SAMPLE_AXES)}")
    (xl, sx), (yl, sy) = SAMPLE_AXES[xname], SAMPLE_AXES[yname]
    pts = {}
    for key, ss in samples.items():
        for s in ss:
            if xname not in s or yname not in s:
                raise InputError(key, f"the sample's .json has no {xname if xname not in s else yname}")
        pts[key] = [(float(s[xname]) * sx, float(s[yname]) * sy) for s in ss]
    if not any(pts.values()):
        raise InputError(None, f"--sample-plot {xname},{yname}: no sample .json to draw")
    b = sample_band(pts)
    with paper_style():
        fig = Figure(figsize=SIZE, layout="constrained")
        ax = fig.subplots()
        fewest, most = int(b["seeds"].min()), int(b["seeds"].max())
        if most > 1:                                # one seed: its points, no band
            for v in pts.values():
                ax.plot([x for x, _ in v], [y for _, y in v], linestyle="none", marker="o",
                        markersize=2.5, color="0.5", label="_seed")
            ax.fill_between(b["x"], b["lo"], b["hi"], color="C0", alpha=0.2, linewidth=0, label="_band")
        ax.plot(b["x"], b["y"], color="C0", marker="o", markersize=4, label="_mean")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        over = f"{fewest}" if fewest == most else f"{fewest}–{most}"
        ax.legend(handles=[Line2D([], [], color="C0", marker="o", label=f"mean over {over} seeds")]
                  + [Line2D([], [], linestyle="none", marker="o", markersize=2.5, color="0.5",
                            label="each seed")] if most > 1 else
                  [Line2D([], [], color="C0", marker="o", label="one seed")])
    return fig, fewest


# ----------------------------------------------------------------------------- the group
def samples_lines(shown: Path, plot: str, samples: list[tuple[Path, str]]) -> list[str]:
    """The samples' figure (--sample-plot X,Y) in SHOWN and its figures.txt line."""
    xname, _, yname = plot.partition(",")
    by_key: dict[str, list[dict]] = {}
    missing = []
    for path, key in samples:
        if not path.is_file():
            missing.append(path.name)
            continue
        try:
            by_key.setdefault(key, []).append(json.loads(path.read_text()))
        except json.JSONDecodeError as exc:
            return [f"MISSING\tsamples {plot}: {path}: not JSON ({exc})"]
    if not by_key:
        return [f"MISSING\tsamples {plot}: no sample .json ({', '.join(missing)})"]
    try:
        fig, fewest = sample_figure(xname, yname, by_key)
    except InputError as exc:
        return [f"MISSING\tsamples {plot}: {exc}"]
    target = shown / f"samples_{xname}_{yname}.png"
    save_figure(fig, target.with_suffix(""))
    most = max(len(v) for v in by_key.values())
    over = f"{fewest}" if fewest == most else f"{fewest}–{most}"
    what = f"mean and min–max band over {over} seeds" if most > 1 else "one seed"
    note = f"; no .json: {', '.join(missing)}" if missing else ""
    return [f"{target}\t{yname} vs {xname} of the samples {', '.join(by_key)}: {what}{note}"]


def figures(group: str, out: Path, shown: Path, plots: list[str], network: bool,
            runs: list[tuple[Path, str]], sample_plot: str | None = None,
            samples: list[tuple[Path, str]] = ()) -> int:
    """The group's figures in SHOWN; SHOWN/figures.txt lists each figure (path, what) or why
    it is missing. runs: (RUNDIR, LABEL), a label repeated for its other seeds; samples:
    (sample .json, KEY) for the samples' figure sample_plot ('X,Y')."""
    out.mkdir(parents=True, exist_ok=True)
    shown.mkdir(parents=True, exist_ok=True)
    for old in shown.glob("*.png"):                 # figures of an earlier call
        old.unlink()
    seeds: dict[str, list[Path]] = {}
    for d, label in runs:
        seeds.setdefault(label, []).append(d)
    labels = list(seeds)
    listing = shown / "figures.txt"
    head = samples_lines(shown, sample_plot, list(samples)) if sample_plot else []
    if not runs:
        listing.write_text("".join(ln + "\n" for ln in head + [f"MISSING\t{k}: the group has no runs"
                                                              for k in plots]))
        return 0
    try:
        rep = make_report([ds[0] for ds in seeds.values()], out, labels=labels,
                          title=f"Figure group {group}: tropdem-post report")
    except InputError as exc:
        why = f"tropdem-post report: {exc}"
        listing.write_text("".join(ln + "\n" for ln in head + [f"MISSING\t{k}: {why}" for k in plots]))
        return 0
    made = {p.name: p for p, _ in rep.comparisons}
    for r in rep.runs:
        made.update((p.name, p) for p, _ in r.files)
    first = [(r.label, r.table) for r in rep.runs]
    several = max(len(ds) for ds in seeds.values()) > 1
    lines = head
    for kind in plots:
        target = shown / f"{file_stem(kind)}.png"
        if several and kind in PANELS and not PANELS[kind].cycles:
            tables, skipped = {}, []
            for label, ds in seeds.items():
                tables[label] = []
                for d in ds:
                    if (d / "table.csv").is_file():
                        tables[label].append(read_table(d / "table.csv"))
                    else:
                        skipped.append(d.name)
            try:
                fig, fewest = band_figure(kind, tables)
            except InputError as exc:
                lines.append(f"MISSING\t{kind}: {exc}")
                continue
            save_figure(fig, target.with_suffix(""))
            note = f"; no table: {', '.join(skipped)}" if skipped else ""
            lines.append(f"{target}\t{kind}: {', '.join(labels)}{_absent_text(kind, first)}; "
                         f"{band_text(kind, fewest)}{note}")
            continue
        stem = file_stem(kind.removeprefix("cyclic-"))
        if len(rep.runs) > 1:
            kinds = {r.run.kind for r in rep.runs}
            names = [f"compare_{t}_{file_stem(kind)}.png" for t in kinds]
        else:
            names = [f"{rep.runs[0].run.name}_{stem}.png"]
        found = [made[n] for n in names if n in made]
        if found:
            seed_note = "; first seed" if several else ""
            for k, p in enumerate(found):
                dest = target if k == 0 else shown / f"{file_stem(kind)}_{k}.png"
                shutil.copyfile(p, dest)
                lines.append(f"{dest}\t{kind}: {', '.join(labels)}{_absent_text(kind, first)}{seed_note}")
        else:
            lines.append(f"MISSING\t{kind}: not drawn by tropdem-post report (no data for it "
                         f"in every run: {', '.join(labels)})")
    if network:
        for r in rep.runs:
            p = made.get(f"{r.run.name}_network.png")
            if p:
                dest = shown / f"network_{r.run.name}.png"
                shutil.copyfile(p, dest)
                lines.append(f"{dest}\tforce network at the end: {r.label}" + ("; first seed" if several else ""))
            else:
                lines.append(f"MISSING\tforce network {r.label}: no particle and contact dumps")
    listing.write_text("".join(ln + "\n" for ln in lines))
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="workflow/post.py", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("figures")
    f.add_argument("--group", required=True)
    f.add_argument("--out", type=Path, required=True, help="tropdem-post's report (remade)")
    f.add_argument("--shown", type=Path, required=True, help="the figures the report shows")
    f.add_argument("--plot", action="append", default=[])
    f.add_argument("--network", action="store_true")
    f.add_argument("--sample-plot", metavar="X,Y", help="a figure of the samples: Y vs X "
                   f"(of {', '.join(SAMPLE_AXES)})")
    f.add_argument("--sample", action="append", default=[], metavar="JSON=KEY")
    f.add_argument("runs", nargs="*", metavar="RUNDIR=LABEL")
    args = ap.parse_args(argv)
    runs, samples = [], []
    for item in args.runs:
        if "=" not in item:
            ap.error(f"{item}: expected RUNDIR=LABEL")
        d, label = item.split("=", 1)
        runs.append((Path(d), label))
    for item in args.sample:
        if "=" not in item:
            ap.error(f"--sample {item}: expected JSON=KEY")
        d, key = item.split("=", 1)
        samples.append((Path(d), key))
    if args.sample_plot and args.sample_plot.count(",") != 1:
        ap.error(f"--sample-plot {args.sample_plot}: expected X,Y")
    return figures(args.group, args.out, args.shown, args.plot, args.network, runs,
                   args.sample_plot, samples)


if __name__ == "__main__":
    sys.exit(main())
