"""`tropdem-post report`: run folders of each test kind → merged table, the figures of the kind
(checked by content through plots/figures.json: axis labels, curves, data ranges), comparison
figures with labels from the summaries; on synthetic run folders whose thermo series are known
in closed form, and (slow) on the quick-preset decks."""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pandas as pd
import pytest

from tests.helpers.runfolders import DUMP_STEPS, P0, SOLID_VOLUME, THERMO_STEPS, series, write_run, write_sample
from tropdem_post import cli, plots
from tropdem_post.errors import InputError
from tropdem_post.plots import FIGURES, LABELS, file_stem
from tropdem_post.runfolder import open_run, run_labels

KPA, PCT = 1e-3, 100.0


def report(folders, out=None, extra=()):
    args = ["report", *map(str, folders), "--no-progress", *extra]
    if out is not None:
        args += ["-o", str(out)]
    assert cli.main(args) == 0
    return out or folders[0]


def meta_of(out):
    return json.loads((pathlib.Path(out) / "plots" / "figures.json").read_text())


def curves(axes):
    """The data curves of an axes (not the marker series, not legend-only handles)."""
    return [ln for ln in axes["lines"] if not ln["markers"]]


def span(values):
    return [float(np.min(values)), float(np.max(values))]


@pytest.fixture(scope="module")
def kinds(tmp_path_factory):
    """One synthetic run folder per test kind, each reported on its own."""
    runs = tmp_path_factory.mktemp("report") / "runs"
    write_sample(runs)
    folders = {test: write_run(runs, test) for test in FIGURES}
    for folder in folders.values():
        report([folder])
    return folders


@pytest.mark.parametrize("test", list(FIGURES))
def test_report_writes_table_and_the_figures_of_the_test_kind(kinds, test):
    folder = kinds[test]
    df = pd.read_csv(folder / "table.csv")
    cols = series(test)
    # 13 thermo rows (the repeated one dropped); every dump step is a thermo step here
    assert df["step"].tolist() == THERMO_STEPS.tolist()
    assert df.loc[df["frame"].notna(), "step"].tolist() == list(DUMP_STEPS)
    assert np.allclose(df["ea"], cols["ea"]) and np.allclose(df["q"], cols["q"], rtol=1e-9)
    assert np.allclose(df["e"], cols["e"], rtol=1e-9)
    frames = df[df["frame"].notna()]
    assert np.allclose(frames["volume"], (1 + frames["th_e"]) * SOLID_VOLUME, rtol=1e-9)
    assert (frames["n_contacts_coarse"] == 18).all()
    expected = {"undrained": {"du"}, "cyclic": {"du", "n_cycles", "cycle"},
                "oedometer": {"sv", "k0"}, "drained": set()}[test]
    assert expected <= set(df.columns)
    assert not ({"du", "n_cycles", "sv", "k0"} - expected) & set(df.columns)
    stems = [file_stem(k.removeprefix("cyclic-")) for k in FIGURES[test]] + ["network", "forces"]
    made = sorted(p.name for p in (folder / "plots").iterdir())
    assert made == sorted([f"{folder.name}_{s}.png" for s in stems] + ["figures.json"])
    meta = meta_of(folder)
    assert sorted(meta) == sorted(f"{folder.name}_{s}" for s in stems)
    readme = (folder / "README.md").read_text()
    assert all(f"`plots/{folder.name}_{s}.png`" in readme for s in stems)


def test_every_plot_kind_is_drawn_with_data(kinds):
    # every figure kind tropdem-post offers belongs to a test kind's report (alone, or as a
    # panel of a layout: the shares of p and q are drawn side by side only), and the report of
    # that kind's synthetic run draws it with data in each of its panels
    drawn = set()
    for test, folder in kinds.items():
        meta = meta_of(folder)
        for kind in FIGURES[test]:
            fig = meta[f"{folder.name}_{file_stem(kind.removeprefix('cyclic-'))}"]
            panels = [ax for ax in fig["axes"] if not ax.get("colorbar")]
            assert panels and all(any(ln["points"] > 1 for ln in curves(ax)) for ax in panels), \
                f"{test}: figure {kind} has a panel without data"
            drawn.add(kind)
            drawn.update(k for row in plots.LAYOUTS.get(kind, ()) for k in row)
    assert set(plots.KINDS) == drawn, f"never drawn: {sorted(set(plots.KINDS) - drawn)}"


def test_drained_figures_by_content(kinds):
    folder, cols = kinds["drained"], series("drained")
    meta = meta_of(folder)
    (ax,) = meta["triaxial_drained_q_ea"]["axes"]
    assert ax["xlabel"] == LABELS["ea"] and ax["ylabel"] == LABELS["q"]
    (line,) = curves(ax)
    assert line["x"] == pytest.approx(span(cols["ea"] * PCT))
    assert line["y"] == pytest.approx(span(cols["q"] * KPA))
    (ax,) = meta["triaxial_drained_e_logp"]["axes"]
    assert ax["xscale"] == "log" and "100" in ax["xticklabels"]
    assert not any("10^" in t or "times" in t or "$" in t for t in ax["xticklabels"])
    # Z_m per phase: lines from compute contact/phases (every thermo row), markers from dumps
    (ax,) = meta["triaxial_drained_zm_ea"]["axes"]
    assert ax["legend"] == ["coarse", "fine", "dump frames"]
    lines = curves(ax)
    assert [ln["points"] for ln in lines] == [13, 13]
    assert lines[0]["y"] == pytest.approx(span(cols["zmc"]))
    marks = [ln for ln in ax["lines"] if ln["markers"]]
    assert [m["points"] for m in marks] == [4, 4]
    assert marks[0]["y"] == pytest.approx([36 / 27, 36 / 27])     # 2 x 18 coarse / 27
    (ax,) = meta["triaxial_drained_a_ea"]["axes"]
    assert ax["legend"] == ["all", "coarse", "fine", "dump frames"]
    # force network of the last frame: three panels framed to the sample (centres ± R, mm),
    # a legend of the phase colours and of the force widths
    net = meta["triaxial_drained_network"]
    assert [a["title"] for a in net["axes"]] == ["all contacts (36)", "coarse contacts (18)",
                                                 "fine contacts (18)"]
    assert net["axes"][0]["xlim"] == pytest.approx([-1.0, 2 * 1.98 + 1.0])
    assert net["axes"][0]["ylim"] == pytest.approx([-1.0, 2 * 1.98 * 0.97 + 1.0])
    assert [a["collections"] for a in net["axes"]] == [1, 1, 1]
    (legend,) = net["legends"]
    assert legend[:2] == ["coarse", "fine"] and legend[2:] == ["$f_n$ = 5 N", "$f_n$ = 2 N", "$f_n$ = 0.5 N"]  # fn max 6 N
    top, bottom = meta["triaxial_drained_q_ea__ev_ea"]["axes"]
    assert top["ylabel"] == LABELS["q"] and bottom["ylabel"] == LABELS["ev"]
    assert bottom["xlabel"] == LABELS["ea"] and top["xlabel"] == ""
    assert curves(bottom)[0]["y"] == pytest.approx(span(cols["ev"] * PCT))
    # which phase carries the stress, from the lattice's dump frames (runfolders.lattice):
    # frame k has 18 coarse bonds along x (2 N, length S0) and 18 fine ones along z (3 + k N,
    # length S0 (1 − 0.01 k)); the attraction-only pairs carry no force. So V σ_coarse =
    # 36 S0 x⊗x, V σ_fine = 18 (3 + k) S0 (1 − 0.01 k) z⊗z, and with c = (3 + k)(1 − 0.01 k):
    # share of p coarse 2/(2 + c), share of q coarse −1/(c − 1) (the x bonds lower q)
    c = np.array([(3 + k) * (1 - 0.01 * k) for k in range(len(DUMP_STEPS))])
    sp, sq = meta["triaxial_drained_sp_ea__sq_ea"]["axes"]
    assert sp["ylabel"] == LABELS["share_p"] and sq["ylabel"] == LABELS["share_q"]
    assert sp["legend"] == ["coarse", "fine"]
    coarse, fine = curves(sp)
    assert coarse["points"] == fine["points"] == len(DUMP_STEPS)
    assert coarse["y"] == pytest.approx(span(2 / (2 + c)))
    assert fine["y"] == pytest.approx(span(c / (2 + c)))
    coarse, fine = curves(sq)
    assert coarse["y"] == pytest.approx(span(-1 / (c - 1)))
    assert fine["y"] == pytest.approx(span(c / (c - 1)))


def test_share_figure_only_for_runs_with_both_phases():
    step = np.arange(4.0)
    table = pd.DataFrame({"step": step, "ea": 0.01 * step, "th_nc": 10.0, "th_nf": 10.0,
                          "th_pc": 30e3, "th_qc": 12e3 * step, "th_pf": 10e3, "th_qf": 0.0})
    run = [("mixture", table)]
    assert plots.both_phases("sp-ea+sq-ea") and not plots.both_phases("q-ea+ev-ea")
    assert plots.available("sp-ea+sq-ea", run)
    sp, sq = plots.figure_metadata(plots.make_plot("sp-ea+sq-ea", run))["axes"]
    # shares of the thermo's pc qc pf qf: p 0.75 / 0.25; q 1 / 0, the first row (q = 0) left out
    assert [ln["y"] for ln in curves(sp)] == [[0.75, 0.75], [0.25, 0.25]]
    assert [(ln["points"], ln["y"]) for ln in curves(sq)] == [(3, [1.0, 1.0]), (3, [0.0, 0.0])]
    pure = [("coarse", table.assign(th_nf=0.0, th_pf=0.0))]
    assert not plots.available("sp-ea+sq-ea", pure)
    assert plots.absent_phases("sp-ea+sq-ea", pure[0][1]) == ["fine"]


def test_undrained_figures_by_content(kinds):
    folder, cols = kinds["undrained"], series("undrained")
    meta = meta_of(folder)
    (ax,) = meta["triaxial_undrained_du_ea"]["axes"]
    assert ax["ylabel"] == LABELS["du"]
    du = (cols["q"] - cols["q"][0]) / 3 - (cols["p"] - cols["p"][0])
    assert curves(ax)[0]["y"] == pytest.approx(span(du * KPA))
    assert curves(ax)[0]["y"][1] == pytest.approx(40 + 50)      # Δq/3 + 0.5 p0 (kPa)
    left, right = meta["triaxial_undrained_q_p__q_ea"]["axes"]
    assert (left["xlabel"], right["xlabel"]) == (LABELS["p"], LABELS["ea"])
    assert left["panel"] == "(a)" and right["panel"] == "(b)"
    # no volumetric or void-ratio figure for a constant-volume test
    assert not any("ev_ea" in k or "e_logp" in k for k in meta)


def test_cyclic_figures_count_the_real_cycles(kinds):
    folder = kinds["cyclic"]
    meta = meta_of(folder)
    ax, bar = meta["cyclic_q_ea"]["axes"]
    assert bar["colorbar"] and bar["ticks"] == [1, 2, 3] and bar["range"] == [0.5, 3.5]
    assert len(curves(ax)) == 3
    left, right = meta["cyclic_pp0_n__du_n"]["axes"]
    assert left["ylabel"] == LABELS["p_p0"] and left["xlabel"] == LABELS["n_cycles"]
    assert curves(left)[0]["x"] == pytest.approx([0, 3])
    assert curves(left)[0]["y"] == pytest.approx([0.4, 1.0])
    readme = (folder / "README.md").read_text()
    assert "| cyclic | number of cycles | 3 " in readme
    assert "| cyclic | final p'/p0 | 0.400 " in readme


def test_oedometer_figures_by_content(kinds):
    folder, cols = kinds["oedometer"], series("oedometer")
    meta = meta_of(folder)
    (ax,) = meta["oedometer_e_logsv"]["axes"]
    assert ax["xlabel"] == LABELS["sv"] and ax["xscale"] == "log"
    assert curves(ax)[0]["x"] == pytest.approx([100, 1000])
    assert curves(ax)[0]["y"] == pytest.approx(span(cols["e"]))
    assert {"100", "200", "500", "1000"} <= set(ax["xticklabels"])
    (ax,) = meta["oedometer_k0_sv"]["axes"]
    assert curves(ax)[0]["y"] == pytest.approx([0.5, 1.1])
    readme = (folder / "README.md").read_text()
    assert "| oedometer | K0 on loading | 0.500 " in readme
    assert "largest σ'v | 1000.0 kPa" in readme


def test_three_run_comparison_with_labels_from_summaries(tmp_path):
    runs = tmp_path / "runs"
    folders = [write_run(runs, "drained", name=f"drained_{ph}", summary={"phase": ph},
                         scale=s, dumps=False)
               for ph, s in (("registry", 1.0), ("coarse", 1.3), ("fine", 0.7))]
    out = report(folders, tmp_path / "cmp")
    meta = meta_of(out)
    top, bottom = meta["compare_drained_q_ea__ev_ea"]["axes"]
    assert top["legend"] == ["mixture", "coarse", "fine"]
    q = series("drained")["q"] * KPA
    assert [c["y"][1] for c in curves(top)] == pytest.approx([q.max() * s for s in (1, 1.3, 0.7)])
    assert len(curves(bottom)) == 3
    readme = (out / "README.md").read_text()
    for kind in FIGURES["drained"]:
        if plots.both_phases(kind):
            # the phases' shares of the stress need per-phase stresses: these runs have
            # neither contact dumps nor compute contact/phases' pc qc pf qf in their thermo
            assert f"compare_drained_{file_stem(kind)}" not in meta
            assert f"{kind} not drawn: its columns are not in the run's output" in readme
            continue
        assert f"compare_drained_{file_stem(kind)}" in meta
    assert "compare_drained_q_ea__ev_ea.png" in readme and "| drained_coarse | peak q |" in readme
    # the same figure from the Python API (what the paper workflow calls)
    tables = [pd.read_csv(f / "table.csv") for f in folders]
    fig = plots.compare(list(zip(["a", "b", "c"], tables)), [["q-ea"], ["ev-ea"]])
    assert plots.figure_metadata(fig)["axes"][0]["legend"] == ["a", "b", "c"]
    # and from `plot` with run folders
    assert cli.main(["plot", *map(str, folders), "--kind", "q-p+q-ea", "-o", str(tmp_path / "p")]) == 0
    assert (tmp_path / "p" / "q_p__q_ea.png").is_file()


def test_labels_from_summaries():
    class R:
        def __init__(self, name, **summary):
            self.name, self.summary = name, summary
    assert run_labels([R("a", p0=100e3, phase="registry"), R("b", p0=300e3, phase="registry")]) \
        == ["p0 = 100 kPa", "p0 = 300 kPa"]
    assert run_labels([R("a", amplitude=0.002), R("b", amplitude=0.005)]) == ["A = 0.2 %", "A = 0.5 %"]
    assert run_labels([R("a", f0=1.5, d0=0.5e-3), R("b", f0=3, d0=1e-3)]) == \
        ["F0 = 1.5 N, D0 = 0.5 mm", "F0 = 3 N, D0 = 1 mm"]
    assert run_labels([R("a", p0=1), R("b", p0=1)]) == ["a", "b"]      # nothing differs


@pytest.mark.parametrize("test", list(FIGURES))
def test_kind_from_summary_name_or_thermo(tmp_path, test):
    folder = write_run(tmp_path, test, name="my_run", dumps=False)
    assert open_run(folder).kind == test                      # from the thermo series
    (folder / "summary.json").write_text(json.dumps({"kind": "oedometer"}))
    assert open_run(folder).kind == "oedometer"               # the summary's kind wins
    assert open_run(folder, "cyclic").kind == "cyclic"        # and --test over both


def test_report_errors_are_named(tmp_path, capsys):
    assert cli.main(["report", str(tmp_path / "nothing"), "--no-progress"]) == 2
    assert f"{tmp_path / 'nothing'}: no such run folder" in capsys.readouterr().err
    a = write_run(tmp_path / "x", "drained", dumps=False)
    b = write_run(tmp_path / "y", "drained", dumps=False)
    assert cli.main(["report", str(a), str(b), "--no-progress"]) == 2
    assert "several run folders: give the output folder" in capsys.readouterr().err
    assert cli.main(["report", str(a), str(b), "-o", str(tmp_path / "o"), "--no-progress"]) == 2
    assert "same name" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert cli.main(["report", str(tmp_path / "empty"), "--no-progress"]) == 2
    assert "not a run folder" in capsys.readouterr().err


def test_table_and_network_take_a_run_folder(tmp_path):
    folder = write_run(tmp_path, "cyclic")
    assert cli.main(["table", str(folder), "--no-progress"]) == 0
    df = pd.read_csv(folder / "table.csv")
    assert {"n_cycles", "cycle", "du"} <= set(df.columns) and df["frame"].notna().sum() == 4
    assert cli.main(["network", str(folder), "-o", str(tmp_path / "net")]) == 0
    assert cli.main(["forces", str(folder), "-o", str(tmp_path / "fn")]) == 0
    assert (tmp_path / "net.png").is_file() and (tmp_path / "fn.png").is_file()


def test_frame_rows_between_thermo_rows_are_interpolated(tmp_path):
    """A dump frame whose step has no thermo row: lab columns linear in step."""
    folder = write_run(tmp_path, "drained", dumps=False)
    from tests.helpers.runfolders import write_dumps
    write_dumps(folder, steps=(0, 110, 200, 300))
    df, _, frames = __import__("tropdem_post.runfolder", fromlist=["x"]).run_table(open_run(folder))
    assert frames == 4 and len(df) == 14
    row = df[df["step"] == 110].iloc[0]
    cols = series("drained")
    assert row["ea"] == pytest.approx(np.interp(110, THERMO_STEPS, cols["ea"]))
    assert row["q"] == pytest.approx(np.interp(110, THERMO_STEPS, cols["q"]))
    assert row["volume"] == pytest.approx((1 + np.interp(110, THERMO_STEPS, cols["e"])) * SOLID_VOLUME)
    assert pd.isna(row["th_q"])


# ------------------------------------------------------------------------------ real decks

@pytest.fixture(scope="module")
def deck_runs(tmp_path_factory):
    from tests.helpers.decks_helpers import run_deck
    runs = tmp_path_factory.mktemp("decks") / "runs"
    run_deck("prepare", runs)
    for deck in ("triaxial_drained", "triaxial_undrained", "cyclic", "oedometer"):
        run_deck(deck, runs)
    return runs


@pytest.mark.slow
def test_report_of_each_quick_deck(deck_runs):
    from tests.helpers.decks_helpers import thermo
    names = {"drained": "triaxial_drained", "undrained": "triaxial_undrained",
             "cyclic": "cyclic", "oedometer": "oedometer"}
    out = report([deck_runs / n for n in names.values()], deck_runs / "report")
    meta = meta_of(out)
    for test, name in names.items():
        t = thermo(deck_runs / name / "thermo.txt")
        df = pd.read_csv(deck_runs / name / "table.csv")
        assert open_run(deck_runs / name).kind == test
        frames = df[df["frame"].notna()]
        # nframes 5 + the end; undrained and cyclic follow p' with a slower rate than the
        # estimate their output intervals come from, so they run longer and dump more frames;
        # the oedometer loads until p' reaches oedo_max, its length estimated with K0 = 0.5
        nframes = len(frames)
        assert (nframes == 6 if test == "drained" else 6 <= nframes <= 12), nframes
        assert frames["Zm_coarse"].notna().all()
        assert df["q"].max() == pytest.approx(t["q"].max())
        for kind in FIGURES[test]:
            assert f"{name}_{file_stem(kind.removeprefix('cyclic-'))}" in meta, (name, kind)
    (ax,) = meta["triaxial_drained_q_ea"]["axes"]
    t = thermo(deck_runs / "triaxial_drained" / "thermo.txt")
    assert curves(ax)[0]["y"][1] == pytest.approx(t["q"].max() * KPA)
    ax, bar = meta["cyclic_q_ea"]["axes"]
    assert bar["ticks"] == [1, 2, 3] and len(curves(ax)) == 3                # quick: 3 cycles
    (ax,) = meta["oedometer_e_logsv"]["axes"]
    t = thermo(deck_runs / "oedometer" / "thermo.txt")
    assert curves(ax)[0]["x"][1] == pytest.approx(t["szz"].max() * KPA)
    net = meta["triaxial_drained_network"]["axes"]
    assert [a["title"].split()[0] for a in net] == ["all", "coarse", "fine"]


@pytest.mark.slow
def test_three_phase_comparison_on_the_quick_decks(deck_runs, tmp_path):
    """The paper's Fig. 7 layout: mixture, pure coarse and pure fine drained, labelled from
    their summaries."""
    from tests.helpers.decks_helpers import run_deck
    runs = deck_runs
    for phase in ("coarse", "fine"):
        run_deck("prepare", runs, phase=phase)
        run_deck("triaxial_drained", runs, phase=phase, name=f"drained_{phase}")
    folders = [runs / "triaxial_drained", runs / "drained_coarse", runs / "drained_fine"]
    out = report(folders, tmp_path / "fig7")
    meta = meta_of(out)
    top, bottom = meta["compare_drained_q_ea__ev_ea"]["axes"]
    assert top["legend"] == ["mixture", "coarse", "fine"]
    assert len(curves(top)) == 3 and len(curves(bottom)) == 3
    # the phases' shares of the stress: the mixture only, the pure samples say why not
    assert "triaxial_drained_sp_ea__sq_ea" in meta
    assert "drained_coarse_sp_ea__sq_ea" not in meta and "drained_fine_sp_ea__sq_ea" not in meta
    readme = (out / "README.md").read_text()
    assert "drained_coarse: sp-ea+sq-ea not drawn: the run has no fine contacts" in readme
    assert "drained_fine: sp-ea+sq-ea not drawn: the run has no coarse contacts" in readme


def test_force_distribution_tail_is_a_density():
    """Exponential forces (P(f/<f>) = m e^(-m x), m the sample mean): merged tail bins still
    integrate to 1 and follow the exponential far into the tail, where plain bins hold
    single counts and zeros."""
    from tropdem_post import contacts_from_arrays
    from tropdem_post.forces import normal_force_distribution
    rng = np.random.default_rng(3)
    fn = rng.exponential(1.0, 4000)
    c = contacts_from_arrays(np.arange(fn.size), np.arange(fn.size) + 1, 1, -1e-6, fn, 0.0, 1.0)
    x, d = normal_force_distribution(c, 60, min_count=20)
    counts, _ = np.histogram(fn / fn.mean(), 60)
    assert (counts == 0).any() and (d > 0).all()            # plain bins have gaps, merged none
    lo = (fn / fn.mean()).min()
    edges = [lo]                                             # merged edges from the centres
    for centre in x:
        edges.append(2 * centre - edges[-1])
    assert np.sum(d * np.diff(edges)) == pytest.approx(1.0, rel=1e-9)
    m = fn.mean()
    tail = x > 3
    assert tail.sum() >= 3
    assert np.allclose(np.log(d[tail]), np.log(m * np.exp(-m * x[tail])), atol=0.45)


def test_dump_files_with_thermo_use_the_cell_volume_not_the_dump_box(tmp_path):
    """`table -p -c -t` on a wall-cell run (the dump box is the particles' shrink-wrap): the
    cell volume of a frame is (1 + thermo e) V_s, so e equals the thermo e — not the box's."""
    folder = write_run(tmp_path, "drained")
    out = tmp_path / "t.csv"
    assert cli.main(["table", "-p", str(folder / "particles.*.dump"), "-c",
                     str(folder / "contacts.*.dump"), "-t", str(folder / "thermo.txt"), "-o",
                     str(out), "--no-progress"]) == 0
    df = pd.read_csv(out)
    e = np.interp(df["step"], THERMO_STEPS, series("drained")["e"])
    assert np.allclose(df["volume"], (1 + e) * SOLID_VOLUME, rtol=1e-9)
    assert np.allclose(df["e"], e, rtol=1e-9)
    assert not np.allclose(df["volume"], df["box_volume"])
    # --volume-from box keeps the dump box
    assert cli.main(["table", "-p", str(folder / "particles.*.dump"), "-t",
                     str(folder / "thermo.txt"), "--volume-from", "box", "-o", str(out),
                     "--no-progress"]) == 0
    box = pd.read_csv(out)
    assert np.allclose(box["volume"], box["box_volume"])


def test_plain_log_tick_labels_over_several_decades():
    df = pd.DataFrame({"p": np.geomspace(5e3, 2e6, 20), "e": np.linspace(1.0, 0.6, 20)})
    (ax,) = plots.figure_metadata(plots.make_plot("e-logp", [("r", df)]))["axes"]
    assert ax["xticklabels"] == ["10", "100", "1000"]          # kPa, decades only, plain
