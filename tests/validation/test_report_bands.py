"""The seeds' bands of the report's comparison figures (workflow/post.py): the loading branch
of a curve, the mean and min–max band over the seeds on the range every seed reached, the band
figure drawn from them, and the figures a group's section shows (written to the report's
figures folder, validation/report.py SHOWN, listed in its figures.txt). Expectations from
closed forms: curves y = a_k x (mean, min, max and standard deviation of a_k times x) and the
synthetic runs of tests/runfolders.py (q scaled per seed)."""
from __future__ import annotations

import importlib.util
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from tests.helpers.runfolders import series, write_run
from tropdem_post.runfolder import open_run, run_table
from tropdem_post.tables import write_table

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("workflow_post", ROOT / "workflow" / "post.py")
post = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(post)
sys.path.insert(0, str(ROOT / "validation"))
import report  # noqa: E402


def test_branch_leaves_out_the_unload_reload_loop():
    c = np.array([0.0, 0.01, 0.02, 0.015, 0.02, 0.03, np.nan])
    y = np.array([0.0, 1.0, 2.0, 1.2, 1.9, 3.0, 5.0])
    cb, xb, yb = post.branch(c, c, y)
    assert cb.tolist() == [0.0, 0.01, 0.02, 0.03]
    assert yb.tolist() == [0.0, 1.0, 2.0, 3.0]          # the first row at 2 %, not the reload's


def test_band_of_proportional_curves():
    """y = a x on three seeds, a = 1, 2, 4, reaching x = 0.20, 0.25 and 0.30 from 0, 0, 0.01:
    on x = 0.01–0.20, mean 7/3 x, min x, max 4x, sd sqrt(7/3) x (sample sd of 1, 2, 4)."""
    curves = []
    for a, (x0, x1) in zip((1.0, 2.0, 4.0), ((0, 0.20), (0, 0.25), (0.01, 0.30))):
        x = np.linspace(x0, x1, 37)
        curves.append((x, x, a * x))
    b = post.band(curves, n=50)
    g = b["grid"]
    assert g[0] == pytest.approx(0.01) and g[-1] == pytest.approx(0.20) and len(g) == 50
    assert b["seeds"] == 3
    np.testing.assert_allclose(b["x"], g)
    np.testing.assert_allclose(b["y"], 7 / 3 * g, rtol=1e-12)
    np.testing.assert_allclose(b["lo"], g, rtol=1e-12)
    np.testing.assert_allclose(b["hi"], 4 * g, rtol=1e-12)
    np.testing.assert_allclose(b["sd"], math.sqrt(7 / 3) * g, rtol=1e-12)


def test_band_of_a_path_is_the_mean_at_equal_control():
    """A q–p′ path: p = 100 + a ea, q = 2 a ea (a = 1, 3): at equal εa the mean path is
    p = 100 + 2 ea, q = 4 ea."""
    ea = np.linspace(0, 0.3, 31)
    b = post.band([(ea, 100 + a * ea, 2 * a * ea) for a in (1.0, 3.0)], n=20)
    np.testing.assert_allclose(b["x"], 100 + 2 * b["grid"])
    np.testing.assert_allclose(b["y"], 4 * b["grid"], atol=1e-12)


def test_band_without_a_common_range_or_rows():
    a = np.linspace(0, 0.1, 5)
    b = np.linspace(0.2, 0.3, 5)
    assert post.band([(a, a, a), (b, b, b)]) is None
    assert post.band([(np.array([0.0]), np.array([0.0]), np.array([1.0]))]) is None
    one = post.band([(a, a, 2 * a)], n=5)
    assert one["seeds"] == 1 and np.isnan(one["sd"]).all()
    np.testing.assert_allclose(one["lo"], one["hi"])


def seed_runs(runs: Path, name: str, scales, test="drained") -> list[Path]:
    """A run on several seeds (q scaled per seed), each with its merged table (rule table)."""
    dirs = []
    for k, s in enumerate(scales):
        d = write_run(runs, test, name=name + ("" if k == 0 else f"_s{k}"), scale=s, dumps=False)
        write_table(run_table(open_run(d))[0], d / "table.csv")
        dirs.append(d)
    return dirs


def mean_lines(fig):
    return [ln for ln in fig.axes[0].lines if ln.get_label() == "_mean"]


def test_band_figure_of_the_synthetic_runs(tmp_path):
    """q–εa of two runs on three seeds: the mean line is q of the mean scale, the shaded band
    spans q of the smallest and the largest scale (tests/runfolders.py series)."""
    runs = {"A": seed_runs(tmp_path, "a", (1.0, 1.1, 1.2)), "B": seed_runs(tmp_path, "b", (2.0, 2.2, 2.4))}
    tables = {k: [pd.read_csv(d / "table.csv", comment="#") for d in ds] for k, ds in runs.items()}
    fig, fewest = post.band_figure("q-ea", tables)
    assert fewest == 3
    base = series("drained")
    lines = mean_lines(fig)
    assert len(lines) == 2
    for ln, mean, lo, hi in zip(lines, (1.1, 2.2), (1.0, 2.0), (1.2, 2.4)):
        x, y = ln.get_xdata() / 100, ln.get_ydata() * 1e3
        np.testing.assert_allclose(y, np.interp(x, base["ea"], mean * base["q"]), rtol=1e-6, atol=1e-6)
    bands = fig.axes[0].collections
    assert len(bands) == 2
    grid = np.linspace(0, base["ea"].max(), post.BAND_POINTS)         # every seed's range
    for coll, lo, hi in zip(bands, (1.0, 2.0), (1.2, 2.4)):
        v = coll.get_paths()[0].vertices
        assert v[:, 1].max() == pytest.approx(np.interp(grid, base["ea"], hi * base["q"]).max() / 1e3, rel=1e-9)
        assert v[:, 1].min() == pytest.approx(lo * base["q"].min() / 1e3, abs=1e-9)
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend[:2] == ["A (3 seeds)", "B (3 seeds)"] and "each seed" in legend
    # q–p′: no band (p′ is not the test's control), the mean path at equal εa
    fig, _ = post.band_figure("q-p", tables)
    assert not fig.axes[0].collections and len(mean_lines(fig)) == 2


def test_group_figures_go_to_the_shown_folder(tmp_path):
    """post.py figures: with several seeds the curve figures are the bands (their own PNGs in
    SHOWN), listed in SHOWN/figures.txt, an earlier PNG there removed; with one seed the
    comparison figure of tropdem-post's report, copied; the report's section links them."""
    runs = tmp_path / "runs"
    a = seed_runs(runs, "fast_a", (1.0, 1.1, 1.2))
    b = seed_runs(runs, "fast_b", (2.0, 2.2, 2.4))
    out_dir = tmp_path / "validation"
    shown = report.shown_dir(out_dir, "7")
    shown.mkdir(parents=True)
    (shown / "stale.png").write_bytes(b"x")
    items = [(d, "A") for d in a] + [(d, "B") for d in b]
    assert post.figures("7", out_dir / "fig7", shown, ["q-ea", "q-p"], False, items) == 0
    assert sorted(p.name for p in shown.glob("*.png")) == ["q_ea.png", "q_p.png"]
    lst = (shown / "figures.txt").read_text().splitlines()
    assert lst[0] == f"{shown / 'q_ea.png'}\tq-ea: A, B; mean and min–max band over 3 seeds"
    assert lst[1] == (f"{shown / 'q_p.png'}\tq-p: A, B; mean path at equal εa over 3 seeds "
                      "(no band: x is not the test's control)")
    lines = report.figure_lines(out_dir, "7", out_dir)
    assert lines[0].startswith("- ![q-ea: A, B;") and "](figures/fig7/q_ea.png)" in lines[0]
    # one seed: the tropdem-post comparison, copied
    one = report.shown_dir(out_dir, "16")
    post.figures("16", out_dir / "fig16", one, ["q-ea"], False, [(a[0], "A"), (b[0], "B")])
    made = out_dir / "fig16" / "plots" / "compare_drained_q_ea.png"
    assert (one / "q_ea.png").read_bytes() == made.read_bytes()
    assert (one / "figures.txt").read_text() == f"{one / 'q_ea.png'}\tq-ea: A, B\n"


def test_sample_band_and_figure(tmp_path):
    """Fig. 5: the fine share against the overlapping pairs of four samples on three seeds
    (fine share 0.9 - 1e-4 n + d_k, d = -0.01, 0, 0.02): per sample the mean 100 (0.9 - 1e-4 n)
    + 1/3 %, min − 1 %, max + 2 %, ordered by the overlaps; the figure draws those (in %), is
    in SHOWN and listed; a sample .json missing on one seed is said (that sample's mean over
    the other two: 100 (0.9 - 0.05) - 0.5 %)."""
    ns, ds = (2000, 500, 1000, 1500), (-0.01, 0.0, 0.02)
    pts = {f"ov{n}": [(n, 100 * (0.9 - 1e-4 * n + d)) for d in ds] for n in ns}
    b = post.sample_band(pts)
    x = np.array(sorted(ns), dtype=float)
    np.testing.assert_allclose(b["x"], x)
    np.testing.assert_allclose(b["y"], 100 * (0.9 - 1e-4 * x) + 1 / 3)
    np.testing.assert_allclose(b["lo"], 100 * (0.9 - 1e-4 * x) - 1)
    np.testing.assert_allclose(b["hi"], 100 * (0.9 - 1e-4 * x) + 2)
    assert b["seeds"].tolist() == [3] * 4
    items = []
    for k, d in enumerate(ds):
        for n in ns:
            j = tmp_path / "samples" / f"ov{n}{'' if k == 0 else f'_s{k}'}.json"
            j.parent.mkdir(exist_ok=True)
            if not (k == 2 and n == 500):
                j.write_text(json.dumps({"overlaps": n, "fine_fraction": 0.9 - 1e-4 * n + d}))
            items.append((j, f"ov{n}"))
    shown = tmp_path / "figures" / "fig5"
    assert post.figures("5", tmp_path / "fig5", shown, [], False, [], "overlaps,fine_fraction", items) == 0
    lst = (shown / "figures.txt").read_text()
    png = shown / "samples_overlaps_fine_fraction.png"
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert lst == (f"{png}\tfine_fraction vs overlaps of the samples ov2000, ov500, ov1000, ov1500: "
                   "mean and min–max band over 2–3 seeds; no .json: ov500_s2.json\n")
    # the figure's mean line and band: in % of the contacts, ordered by the overlaps
    by_key = {}
    for j, key in items:
        if j.is_file():
            by_key.setdefault(key, []).append(json.loads(j.read_text()))
    fig, fewest = post.sample_figure("overlaps", "fine_fraction", by_key)
    assert fewest == 2
    ax = fig.axes[0]
    mean = next(ln for ln in ax.lines if ln.get_label() == "_mean")
    want = 100 * (0.9 - 1e-4 * x) + np.array([-0.5, 1 / 3, 1 / 3, 1 / 3])
    np.testing.assert_allclose(mean.get_xdata(), x)
    np.testing.assert_allclose(mean.get_ydata(), want)
    v = ax.collections[0].get_paths()[0].vertices
    assert v[:, 1].min() == pytest.approx(100 * (0.9 - 0.2) - 1)          # ov2000's lowest seed
    assert v[:, 1].max() == pytest.approx(100 * (0.9 - 0.05) + 0.0)       # ov500: no +2 % seed
    seeds = [ln for ln in ax.lines if ln.get_label() == "_seed"]
    assert sum(len(ln.get_xdata()) for ln in seeds) == 11
    assert ax.get_ylabel() == "Fine share of the contacts (%)"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["mean over 2–3 seeds", "each seed"]
    # one seed: its points (the mean line), no band, said so
    fig, fewest = post.sample_figure("overlaps", "fine_fraction", {"a": [{"overlaps": 1, "fine_fraction": 0.5}],
                                                                   "b": [{"overlaps": 2, "fine_fraction": 0.4}]})
    ax = fig.axes[0]
    assert fewest == 1 and not ax.collections
    assert [ln.get_label() for ln in ax.lines] == ["_mean"]
    np.testing.assert_allclose(ax.lines[0].get_ydata(), [50.0, 40.0])
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["one seed"]


def test_sample_figure_bad_input(tmp_path):
    """An axis that is not a sample number, a .json without it, no .json at all or a broken
    one: an InputError naming it, or a MISSING line in figures.txt saying why."""
    with pytest.raises(post.InputError, match="nope is not one of overlaps, fine_fraction, e, A"):
        post.sample_figure("overlaps", "nope", {})
    with pytest.raises(post.InputError, match="ov500: the sample's .json has no fine_fraction"):
        post.sample_figure("overlaps", "fine_fraction", {"ov500": [{"overlaps": 500}]})
    with pytest.raises(post.InputError, match="no sample .json to draw"):
        post.sample_figure("overlaps", "fine_fraction", {"ov500": []})
    shown = tmp_path / "shown"
    gone = tmp_path / "ov500.json"
    post.figures("5", tmp_path / "fig5", shown, [], False, [], "overlaps,fine_fraction", [(gone, "ov500")])
    assert (shown / "figures.txt").read_text() == (
        "MISSING\tsamples overlaps,fine_fraction: no sample .json (ov500.json)\n")
    gone.write_text("{not json")
    post.figures("5", tmp_path / "fig5", shown, [], False, [], "overlaps,fine_fraction", [(gone, "ov500")])
    assert (shown / "figures.txt").read_text().startswith(
        f"MISSING\tsamples overlaps,fine_fraction: {gone}: not JSON")
    assert not list(shown.glob("*.png"))
    post.figures("5", tmp_path / "fig5", shown, ["q-ea"], False, [])          # a kind, no runs
    assert (shown / "figures.txt").read_text() == "MISSING\tq-ea: the group has no runs\n"
    for bad in (["--sample-plot", "overlaps"], ["--sample-plot", "overlaps,fine_fraction", "--sample", "x.json"]):
        with pytest.raises(SystemExit):
            post.main(["figures", "--group", "5", "--out", str(tmp_path / "o"), "--shown", str(shown), *bad])


def test_samples_section_links_the_sample_figure(tmp_path, monkeypatch):
    """Fig. 5 end to end below the workflow: the samples of claim 5.fine_falls on the three
    seeds (tests/validation/test_validation_claims.py build), their figure by post.py's command line (the
    arguments the Snakefile gives), the group's section linking it with the samples' caption."""
    from tests.validation.test_validation_claims import CONFIG, LEVEL, build
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "5.fine_falls", [True] * 3)
    out = tmp_path / CONFIG["levels"][LEVEL]["out"]
    shown = report.shown_dir(out, "5")
    g = CONFIG["groups"]["5"]
    args = ["figures", "--group", "5", "--out", str(out / "fig5"), "--shown", str(shown),
            "--sample-plot", g["sample_plot"]]
    seeds = report.C.group_seeds(CONFIG, LEVEL, "5")
    assert len(seeds) == 3
    for k in g["samples"]:
        for seed in seeds:
            args += ["--sample", f"runs/paper/samples/{k}{report.C.seed_suffix(CONFIG, seed)}.json={k}"]
    assert post.main(args) == 0
    text = report.section(CONFIG, LEVEL, "5", out)
    assert ("**Figures** (samples on 3 seeds: per sample the seeds' mean (line), their min–max "
            "band (shaded) and each seed (dots))") in text
    link = next(ln for ln in text.splitlines() if ln.startswith("- ![fine_fraction vs overlaps"))
    assert "](figures/fig5/samples_overlaps_fine_fraction.png)" in link
    assert "mean and min–max band over 3 seeds" in link and "no .json" not in link
    assert "runs on 3 seeds" not in text


def test_workflow_gives_the_sample_figure_every_seeds_samples(tmp_path):
    """The Snakefile's figures job of Fig. 5 (a dry run, -p): --sample-plot of the config and a
    --sample JSON=KEY for each of its four samples on each of the level's three seeds (the first
    seed's plain names, the others _s<seed>); a group without sample_plot gets none."""
    from tests.workflow.test_workflow import CONFIG, snakemake
    proc = snakemake(tmp_path, "-p", "--config", "level=fast", "fig=5")
    assert proc.returncode == 0, proc.stdout[-3000:]
    cmd = next(ln for ln in proc.stdout.splitlines() if "workflow/post.py figures --group 5" in ln)
    assert f"--sample-plot {CONFIG['groups']['5']['sample_plot']} " in cmd
    got = re.findall(r"--sample (\S+)", cmd)
    seeds = CONFIG["seeds"]["values"]
    want = [f"runs/paper/samples/{k}{'' if s == seeds[0] else f'_s{s}'}.json={k}"
            for k in CONFIG["groups"]["5"]["samples"] for s in seeds]
    assert got == want
    proc = snakemake(tmp_path, "-p", "--config", "level=fast", "fig=16")
    assert proc.returncode == 0, proc.stdout[-3000:]
    cmd = next(ln for ln in proc.stdout.splitlines() if "workflow/post.py figures --group 16" in ln)
    assert "--sample" not in cmd


@pytest.mark.slow
def test_quick_samples_group_end_to_end(tmp_path):
    """make paper LEVEL=quick FIG=5 (four quick samples, one seed, seconds): the samples'
    figure is made, listed with the config's samples and 'one seed', linked from REPORT.md; the
    section's caption says one seed."""
    from tests.workflow.test_workflow import CONFIG, snakemake
    proc = snakemake(tmp_path, "--config", "level=quick", "fig=5", dry=False)
    assert proc.returncode == 0, proc.stdout[-4000:]
    out = tmp_path / CONFIG["levels"]["quick"]["out"]
    shown = out / report.SHOWN / "fig5"
    png = f"{CONFIG['levels']['quick']['out']}/{report.SHOWN}/fig5/samples_overlaps_fine_fraction.png"
    samples = ", ".join(CONFIG["groups"]["5"]["samples"])
    assert (shown / "figures.txt").read_text() == (
        f"{png}\tfine_fraction vs overlaps of the samples {samples}: one seed\n")
    assert (tmp_path / png).read_bytes()[:4] == b"\x89PNG"
    rep = (out / "REPORT.md").read_text()
    assert f"]({report.SHOWN}/fig5/samples_overlaps_fine_fraction.png)" in rep
    assert "**Figures** (one seed)" in (out / "sections" / "fig5.md").read_text()
