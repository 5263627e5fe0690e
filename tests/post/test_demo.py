"""``make demo`` (tropdem_post.demo): the post-processing half on small synthetic run folders in
the decks' output format, its error messages, and (slow) the whole demo on the real decks."""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pandas as pd
import pytest

from tests.helpers.runfolders import DUMP_STEPS, R, write_run, write_sample
from tropdem_post import cli, demo
from tropdem_post.plots import FIGURES, file_stem

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture()
def runs(tmp_path):
    d = tmp_path / "demo"
    write_run(d, "drained")
    write_run(d, "cyclic")
    write_sample(d)
    return d


def stems(test):
    return [file_stem(k.removeprefix("cyclic-")) for k in FIGURES[test]] + ["network", "forces"]


EXPECTED_PLOTS = [f"triaxial_drained_{k}.png" for k in stems("drained")] + \
                 [f"cyclic_{k}.png" for k in stems("cyclic")]


def test_postprocessing_makes_tables_plots_readme(runs, capsys):
    assert demo.main(["--skip-lammps", "--runs", str(runs), "--no-progress"]) == 0
    out = capsys.readouterr().out
    plots = sorted(p.name for p in (runs / "plots").iterdir())
    assert plots == sorted(EXPECTED_PLOTS + ["figures.json"])
    meta = json.loads((runs / "plots" / "figures.json").read_text())
    assert sorted(meta) == sorted(p[:-4] for p in EXPECTED_PLOTS)

    drained = pd.read_csv(runs / "triaxial_drained" / "table.csv")
    assert len(drained) == 13                         # thermo rows, the repeated one dropped
    assert drained["step"].is_monotonic_increasing and drained["step"].is_unique
    frames = drained[drained["frame"].notna()]
    assert frames["step"].tolist() == list(DUMP_STEPS)
    # dump-derived quantities on the frame rows: 18 coarse + 18 fine touching, 18 attraction-only
    assert (frames["n_contacts_coarse"] == 18).all() and (frames["n_attraction"] == 18).all()
    # the cell volume of a frame is (1 + e) V_s with the thermo e: e of the table = thermo e
    assert np.allclose(drained["e"], drained["th_e"])
    assert np.allclose(frames["volume"], (1 + frames["th_e"]) * 27 * 4 / 3 * np.pi * R ** 3)
    assert np.allclose(drained["q"], drained["th_q"]) and np.allclose(drained["p"], drained["th_p"])

    cyclic = pd.read_csv(runs / "cyclic" / "table.csv")
    assert {"du", "n_cycles", "cycle"} <= set(cyclic.columns)
    assert cyclic["n_cycles"].iloc[-1] == pytest.approx(3.0, abs=1e-9)   # the deck's count
    assert cyclic["cycle"].max() == 3 and cyclic["cycle"].min() == 1

    readme = (runs / "README.md").read_text()
    for name in EXPECTED_PLOTS:
        assert f"`plots/{name}`" in readme
    for name in ("triaxial_drained/table.csv", "cyclic/table.csv"):
        assert f"`{name}`" in readme
    assert "sample `quick_registry_walls_p100e3`" in readme and "## Timings" in readme
    # key numbers: peak q, final e, cycles, final p'/p0 — the same in the README and on stdout
    q = drained["q"].to_numpy()
    assert f"{q.max() / 1e3:.1f} kPa" in readme
    assert f"final e | {drained['e'].iloc[-1]:.4f}" in readme
    assert "| cyclic | number of cycles | 3 " in readme
    assert f"final p'/p0 | {cyclic['p'].iloc[-1] / cyclic['p'].iloc[0]:.3f}" in readme
    for line in readme.splitlines():
        if line.startswith("| ") or line.startswith("- `"):
            assert line in out


def test_demo_output_is_that_of_report(runs, tmp_path, capsys):
    """The demo makes nothing of its own: its tables and figures are those of
    `tropdem-post report` of the same run folders."""
    assert demo.main(["--skip-lammps", "--runs", str(runs), "--no-progress"]) == 0
    demo_tables = {n: (runs / n / "table.csv").read_text() for n in ("triaxial_drained", "cyclic")}
    demo_meta = json.loads((runs / "plots" / "figures.json").read_text())
    out = tmp_path / "report"
    assert cli.main(["report", str(runs / "triaxial_drained"), str(runs / "cyclic"), "-o",
                     str(out), "--no-progress"]) == 0
    for name, text in demo_tables.items():
        assert (runs / name / "table.csv").read_text() == text
    assert json.loads((out / "plots" / "figures.json").read_text()) == demo_meta
    assert sorted(p.name for p in (out / "plots").iterdir()) == \
        sorted(p.name for p in (runs / "plots").iterdir())


def test_a_missing_run_folder_is_named(runs, capsys):
    import shutil
    shutil.rmtree(runs / "cyclic")
    assert demo.main(["--skip-lammps", "--runs", str(runs), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert f"{runs / 'cyclic'}: no such run folder" in err and "--skip-lammps" in err
    assert not (runs / "README.md").exists()


def test_a_missing_thermo_table_is_named(runs, capsys):
    (runs / "cyclic" / "thermo.txt").unlink()
    assert demo.main(["--skip-lammps", "--runs", str(runs), "--no-progress"]) == 1
    err = capsys.readouterr().err
    assert "cyclic/thermo.txt: no such file" in err


def fake_lammps(tmp_path, fail_on):
    """A bin folder whose 'lmp' prints a thermo block and fails (status 3) on one deck."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    script = bin_dir / "lmp"
    script.write_text(f"""#!{sys.executable}
import sys
deck = sys.argv[sys.argv.index("-in") + 1]
print("LAMMPS (fake)")
print("   Step   Time")
print("   0   0")
print("Loop time of 0.1 on 1 procs")
if deck.endswith({fail_on!r}):
    print("ERROR: Unknown fix style damping/nothing (src/modify.cpp:924)")
    sys.exit(3)
""")
    script.chmod(0o755)
    return bin_dir


def test_a_failing_deck_names_deck_and_log(tmp_path, capsys):
    root = tmp_path / "repo"
    for deck in demo.DECKS:
        (root / deck.path).parent.mkdir(parents=True, exist_ok=True)
        (root / deck.path).write_text("# stub\n")
    bin_dir = fake_lammps(tmp_path, "triaxial_drained.in")
    status = demo.main(["--runs", "runs/demo", "--no-progress"], root=root, bin_dir=bin_dir)
    assert status == 1
    err = capsys.readouterr().err
    assert "decks/triaxial_drained.in failed (lmp exit status 3)" in err
    assert "runs/demo/logs/triaxial_drained.log" in err
    assert "ERROR: Unknown fix style damping/nothing" in err
    log = (root / "runs/demo/logs/triaxial_drained.log").read_text()
    assert "-var preset quick -var runs runs/demo" in log and "ERROR: Unknown fix style" in log
    assert (root / "runs/demo/logs/prepare.log").is_file()           # the deck before ran
    assert not (root / "runs/demo/logs/cyclic.log").exists()          # the one after did not


def test_commands(tmp_path):
    bin_dir = fake_lammps(tmp_path, "none")
    deck = demo.DECKS[1]
    assert demo.lammps_command(deck, "runs/demo", 1, bin_dir)[:7] == [
        str(bin_dir / "lmp"), "-in", "decks/triaxial_drained.in", "-var", "preset", "quick", "-var"]
    with pytest.raises(demo.DemoError, match="mpirun"):
        demo.lammps_command(deck, "runs/demo", 2, bin_dir)
    (bin_dir / "mpirun").write_text("")
    assert demo.lammps_command(deck, "runs/demo", 2, bin_dir)[:3] == [str(bin_dir / "mpirun"), "-np", "2"]
    with pytest.raises(demo.DemoError, match="run 'make' first"):
        demo.lammps_command(deck, "runs/demo", 1, tmp_path)


def test_missing_decks_are_named(tmp_path, capsys):
    assert demo.main(["--runs", str(tmp_path / "out"), "--no-progress"], root=tmp_path,
                     bin_dir=fake_lammps(tmp_path, "none")) == 1
    assert "decks/prepare.in: no such deck" in capsys.readouterr().err


@pytest.mark.slow
@pytest.mark.timeout(2400)
def test_whole_demo_on_the_real_decks(tmp_path, capsys):
    missing = [d.path for d in demo.DECKS if not (ROOT / d.path).is_file()]
    if missing:
        pytest.skip(f"decks not written yet: {', '.join(missing)}")
    runs = tmp_path / "demo"
    status = demo.main(["--runs", str(runs), "--np", "1", "--no-progress"], root=ROOT)
    captured = capsys.readouterr()
    assert status == 0, captured.err
    for name in EXPECTED_PLOTS:
        assert (runs / "plots" / name).is_file(), name
    drained = pd.read_csv(runs / "triaxial_drained" / "table.csv")
    assert drained["frame"].notna().sum() >= 2 and drained["q"].max() > 0
    cyclic = pd.read_csv(runs / "cyclic" / "table.csv")
    assert cyclic["n_cycles"].iloc[-1] > 1
    readme = (runs / "README.md").read_text()
    assert "peak q" in readme and "final p'/p0" in readme and "number of cycles" in readme
