"""Dumps → table → plots end to end on a lattice whose every quantity is known by hand."""
import gzip
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pandas as pd
import pytest

from tropdem_post import cli, read_contacts, read_particles
from tropdem_post.network import network_segments
from tropdem_post import plots
from tropdem_post.errors import InputError
from tropdem_post.plots import make_plot

S0, R, FRAMES = 1e-3, 0.52e-3, 4        # lattice spacing, radius (m)
F_COARSE, F_ATTRACT = 2.0, 0.5          # N


def lattice_frame(k):
    """3×3×3 lattice (spacing S0 on x, 1.1 S0 on y, S0(1 − 0.01k) on z) and one far particle.

    Bonds on x are touching coarse contacts (fn = 2 N), on z touching fine contacts
    (fn = 3 + k N), on y fine attraction-only pairs (gap 0.06 mm, 0.5 N pulling together).
    """
    sz = S0 * (1 - 0.01 * k)
    ijk = np.array(np.meshgrid(range(3), range(3), range(3), indexing="ij")).reshape(3, -1).T
    x = np.vstack([ijk * [S0, 1.1 * S0, sz], [[9e-3, 9e-3, 9e-3]]])
    rows = []
    for axis, (phase, fn, pull) in enumerate([(1, F_COARSE, 0), (2, 0.0, F_ATTRACT), (2, 3.0 + k, 0)]):
        for a in np.flatnonzero(ijk[:, axis] < 2):
            b = int(np.flatnonzero((ijk == ijk[a] + np.eye(3, dtype=int)[axis]).all(axis=1))[0])
            branch = x[b] - x[a]                    # particle 1 = b, particle 2 = a
            n = branch / np.linalg.norm(branch)
            force = (fn - pull) * n
            rows.append([b + 1, a + 1, phase, np.linalg.norm(branch) - 2 * R, fn, *force, *branch])
    rows.append([1, 28, 0, 5e-3, 0, 0, 0, 0, 1e-3, 1e-3, 1e-3])   # within cutoff, no interaction
    return x, np.array(rows)


def write_run(d, gz=False):
    head = "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {}\n{}\nITEM: BOX BOUNDS ff ff ff\n-1e-3 1e-2\n-1e-3 1e-2\n-1e-3 {}\n"
    opener = gzip.open if gz else open
    with opener(d / "p.dump", "wt") as fp, opener(d / "c.dump", "wt") as fc:
        for k in range(FRAMES):
            x, rows = lattice_frame(k)
            lz_hi = -1e-3 + 1.1e-2 * (1 - 0.01 * k)
            fp.write(head.format(100 * k, "ATOMS", len(x), lz_hi) + "ITEM: ATOMS id type x y z radius\n")
            fp.writelines(f"{i + 1} 1 " + " ".join(repr(float(v)) for v in (*xi, R)) + "\n"
                          for i, xi in enumerate(x))
            fc.write(head.format(100 * k, "ENTRIES", len(rows), 1e-2) +
                     "ITEM: ENTRIES id1 id2 phase gap fn fx fy fz dx dy dz\n")
            fc.writelines(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)
    (d / "thermo.csv").write_text("step,volume,ea,ev\n" + "".join(
        f"{100 * k},{1e-6 * (1 - 0.01 * k)!r},{0.01 * k},{0.02 * k}\n" for k in range(FRAMES)))


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("lattice")
    write_run(d)
    assert cli.main(["table", "-p", str(d / "p.dump"), "-c", str(d / "c.dump"), "-t",
                     str(d / "thermo.csv"), "-o", str(d / "run.csv"), "--no-progress"]) == 0
    return d


def test_table_matches_the_lattice_by_hand(run_dir):
    df = pd.read_csv(run_dir / "run.csv")
    k = np.arange(FRAMES)
    V = 1e-6 * (1 - 0.01 * k)
    assert df["step"].tolist() == (100 * k).tolist() and df["frame"].tolist() == k.tolist()
    assert np.allclose(df["volume"], V, rtol=1e-15) and np.allclose(df["ea"], 0.01 * k)
    # 18 bonds per axis; 36 touching contacts; 28 particles of which the far one rattles
    assert (df["n_contacts"] == 36).all() and (df["n_contacts_coarse"] == 18).all()
    assert (df["n_attraction"] == 18).all() and (df["fine_fraction"] == 0.5).all()
    assert np.allclose(df["Z"], 72 / 28) and np.allclose(df["Zm"], 72 / 27)
    assert np.allclose(df["Zm_coarse"], 36 / 27) and np.allclose(df["Zm_fine"], 36 / 27)
    assert (df["n_rattlers"] == 1).all()
    # touching normals: coarse all x, fine all z
    assert np.allclose(df["A"], 0.75) and np.allclose(df["A_coarse"], -1.5)
    assert np.allclose(df["A_fine"], 3.0)
    sxx = 18 * F_COARSE * S0 / V
    syy = -18 * F_ATTRACT * 1.1 * S0 / V
    szz = 18 * (3.0 + k) * S0 * (1 - 0.01 * k) / V
    assert np.allclose(df["lw_sxx"], sxx, rtol=1e-12) and np.allclose(df["lw_syy"], syy, rtol=1e-12)
    assert np.allclose(df["lw_szz_fine"], szz, rtol=1e-12) and np.allclose(df["lw_szz_coarse"], 0)
    assert np.allclose(df["p"], (sxx + syy + szz) / 3, rtol=1e-12)
    assert np.allclose(df["q"], szz - (sxx + syy) / 2, rtol=1e-12)
    vs = 28 * 4 / 3 * np.pi * R ** 3
    assert np.allclose(df["e"], V / vs - 1, rtol=1e-12)
    assert np.allclose(df["fn_mean"], (18 * 2 + 18 * (3 + k)) / 36)
    assert np.allclose(df["th_ev"], 0.02 * k)


def test_gzip_dumps_and_box_volume(tmp_path, run_dir):
    write_run(tmp_path, gz=True)
    assert cli.main(["table", "-p", str(tmp_path / "p.dump"), "-c", str(tmp_path / "c.dump"),
                     "-o", str(tmp_path / "run.csv"), "--no-progress"]) == 0
    box = pd.read_csv(tmp_path / "run.csv")
    lz = 1.1e-2 * (1 - 0.01 * np.arange(FRAMES))
    assert np.allclose(box["volume"], 1.1e-2 ** 2 * lz)      # no thermo: the dump box
    assert np.allclose(box["ea"], 1 - lz / lz[0])
    ref = pd.read_csv(run_dir / "run.csv")
    assert np.allclose(box["lw_szz"] * box["volume"], ref["lw_szz"] * ref["volume"], rtol=1e-12)


def test_plots_of_the_run_exist_and_cyclic_ones_are_skipped(run_dir, capsys):
    figs = run_dir / "figs"
    assert cli.main(["plot", str(run_dir / "run.csv"), str(run_dir / "run.csv"), "--label",
                     "mixture", "fine", "-o", str(figs), "--format", "png", "pdf"]) == 0
    out = capsys.readouterr()
    names = {"q_ea", "ev_ea", "q_p", "e_logp", "zm_ea", "a_ea", "q_ea__ev_ea", "q_p__q_ea",
             "sp_ea", "sq_ea", "sp_ea__sq_ea"}    # the shares: the dumps have both phases
    assert sorted(p.name for p in figs.iterdir()) == sorted(f"{n}.{e}" for n in names for e in ("png", "pdf"))
    assert all(p.stat().st_size > 1000 for p in figs.iterdir())
    assert "skipped cyclic-q-ea" in out.err and "skipped du-n" in out.err
    assert "skipped e-logsv" in out.err and "skipped pp0-n+du-n" in out.err


def test_plotted_curve_is_the_table(run_dir):
    df = pd.read_csv(run_dir / "run.csv")
    for kind, x, y, sx, sy in [("q-ea", "ea", "q", 100, 1e-3), ("e-logp", "p", "e", 1e-3, 1)]:
        (line,) = make_plot(kind, [("run", df)]).axes[0].get_lines()
        assert np.allclose(line.get_xdata(), df[x] * sx, rtol=1e-12)
        assert np.allclose(line.get_ydata(), df[y] * sy, rtol=1e-12)
    lines = make_plot("zm-ea", [("run", df)]).axes[0].get_lines()
    assert [ln.get_label() for ln in lines] == ["coarse", "fine"]
    assert np.allclose(lines[1].get_ydata(), df["Zm_fine"])


def test_pure_sample_draws_the_phases_it_has():
    """All coarse (no fine contact in any row) and all fine: the per-phase figures draw the
    phases that exist and the legend names the absent one; the thermo's 0 of an empty phase is
    not drawn as a curve. A table without any data for the figure is still an error."""
    ea = np.linspace(0, 0.1, 6)
    coarse = pd.DataFrame({"ea": ea, "th_nc": 50, "th_nf": 0, "th_a": 0.1 * ea, "th_ac": 0.1 * ea,
                           "th_af": 0.0, "th_zmc": 3.0, "th_zmf": 0.0})
    fine = pd.DataFrame({"ea": ea, "th_nc": 0, "th_nf": 80, "th_a": -ea, "th_ac": 0.0,
                         "th_af": -ea, "th_zmc": 0.0, "th_zmf": 4.0})
    mix = coarse.assign(th_nf=30, th_af=0.5 * ea, th_zmf=2.0)
    runs = [("all coarse", coarse), ("all fine", fine), ("mixture", mix)]
    assert plots.absent_phases("a-ea", coarse) == ["fine"]
    assert plots.absent_phases("zm-ea", fine) == ["coarse"] and plots.absent_phases("a-ea", mix) == []
    for kind, per_run in (("a-ea", (2, 2, 3)), ("zm-ea", (1, 1, 2))):
        assert plots.available(kind, runs)
        meta = plots.figure_metadata(make_plot(kind, runs))["axes"][0]
        assert len(meta["lines"]) == sum(per_run)
        assert "all coarse (no fine contacts)" in meta["legend"]
        assert "all fine (no coarse contacts)" in meta["legend"] and "mixture" in meta["legend"]
    lines = make_plot("a-ea", [("all fine", fine)]).axes[0].get_lines()
    assert [ln.get_label() for ln in lines] == ["all", "fine"]
    assert np.allclose(lines[1].get_ydata(), -100 * ea / 100)
    empty = pd.DataFrame({"ea": ea, "th_nc": 0, "th_nf": 0, "q": 1.0})
    assert not plots.available("a-ea", [("none", empty)])
    with pytest.raises(InputError):
        make_plot("a-ea", [("none", empty)])


def cyclic_thermo(path, cycles=3, per_quarter=5):
    """Strain-controlled cycles of amplitude 1 %, p' falling 2 kPa per frame, q ∝ εa."""
    quarter = np.linspace(0, 1, per_quarter + 1)[1:]
    wave = np.concatenate([quarter, 1 - quarter, -quarter, quarter - 1] * cycles)
    ea = 0.01 * np.concatenate([[0.0], wave])
    p = 100e3 - 2e3 * np.arange(ea.size)
    q = 5e6 * ea
    sxx = p - q / 3                             # σzz − σxx = q, (2σxx + σzz)/3 = p
    pd.DataFrame({"step": 10 * np.arange(ea.size), "ea": ea, "ev": 0.0, "sxx": sxx, "syy": sxx,
                  "szz": sxx + q}).to_csv(path, sep=" ", index=False)
    return ea, p, q


def test_cyclic_table_and_plots_from_thermo_only(tmp_path):
    ea, p, q = cyclic_thermo(tmp_path / "thermo.txt")
    assert cli.main(["table", "-t", str(tmp_path / "thermo.txt"), "--test", "cyclic",
                     "-o", str(tmp_path / "cyc.csv")]) == 0
    df = pd.read_csv(tmp_path / "cyc.csv")
    assert np.allclose(df["p"], p) and np.allclose(df["q"], q)
    assert np.allclose(df["du"], (q - q[0]) / 3 - (p - p[0]))
    assert np.allclose(df["n_cycles"], np.arange(ea.size) / 20)      # 20 frames per cycle
    assert df["cycle"].tolist() == [1] * 21 + [2] * 20 + [3] * 20
    fig = make_plot("cyclic-q-ea", [("cyc", df)])
    lines = fig.axes[0].get_lines()
    assert len(lines) == 3                                # one line per cycle
    assert np.allclose(lines[1].get_xdata(), df["ea"][21:42] * 100)   # into the next cycle
    assert cli.main(["plot", str(tmp_path / "cyc.csv"), "--kind", "cyclic-q-ea", "cyclic-q-p",
                     "du-n", "-o", str(tmp_path / "figs")]) == 0
    assert sorted(f.name for f in (tmp_path / "figs").iterdir()) == \
        ["cyclic_q_ea.png", "cyclic_q_p.png", "du_n.png"]


def test_network_slice_and_picture(run_dir):
    particles = next(iter(read_particles(run_dir / "p.dump")))
    contacts = next(iter(read_contacts(run_dir / "c.dump")))
    seg, fn, phase = network_segments(particles, contacts, axis="y", slab=0.5e-3, centre=1.1e-3)
    # middle y layer: 6 coarse bonds on x and 6 fine on z; attraction-only y pairs not drawn
    assert len(seg) == 12 and sorted(phase.tolist()) == [1] * 6 + [2] * 6
    assert sorted(set(fn.tolist())) == [2.0, 3.0]
    assert np.allclose(np.abs(seg[:, 0] - seg[:, 1]).sum(axis=1), S0)   # (x, z) ends 1 mm apart
    assert len(network_segments(particles, contacts, axis="y")[0]) == 36
    assert cli.main(["network", "-p", str(run_dir / "p.dump"), "-c", str(run_dir / "c.dump"),
                     "--frame", "0", "-o", str(run_dir / "net.png")]) == 0
    assert cli.main(["forces", "-c", str(run_dir / "c.dump"), "--step", "300",
                     "-o", str(run_dir / "fn")]) == 0
    assert (run_dir / "net.png").stat().st_size > 1000 and (run_dir / "fn.png").stat().st_size > 1000


@pytest.mark.parametrize("command", [[], ["report"], ["table"], ["plot"], ["network"], ["forces"]])
def test_help_of_each_subcommand(command, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main([*command, "--help"])
    assert exc.value.code == 0 and "usage: tropdem-post" in capsys.readouterr().out
