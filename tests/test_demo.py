"""``make demo`` (tropdem_post.demo): the post-processing half on small synthetic run folders in
the decks' output format, its error messages, and (slow) the whole demo on the real decks."""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "postprocess"))

import numpy as np
import pandas as pd
import pytest

from tropdem_post import demo

ROOT = pathlib.Path(__file__).resolve().parents[1]
THERMO_COLS = "step time ea ev sxx syy szz p q e inum ex ey nc nf ngap nreg zm zmc zmf a ac af"
CONTACT_COLS = ("id1 id2 phase gap fn fa ftx fty ftz ft mrx mry mrz mr slide rslip "
                "fx fy fz dx dy dz")
R, S0 = 1e-3, 1.98e-3            # radius, lattice spacing (m): neighbours overlap by 0.04 mm
DUMP_STEPS = (0, 100, 200, 300)
P0 = 100e3


def lattice(k):
    """3×3×3 spheres, z squeezed by 1 % per frame; bonds along x coarse (2 N), along z fine
    (3 + k N), along y fine attraction-only pairs (spacing 2.1 R), one phase-0 row."""
    ijk = np.array(np.meshgrid(range(3), range(3), range(3), indexing="ij")).reshape(3, -1).T
    x = ijk * [S0, 2.1 * R, S0 * (1 - 0.01 * k)]
    rows = []
    for axis, (phase, fn) in enumerate([(1, 2.0), (2, 0.0), (2, 3.0 + k)]):
        for a in np.flatnonzero(ijk[:, axis] < 2):
            b = int(np.flatnonzero((ijk == ijk[a] + np.eye(3, dtype=int)[axis]).all(axis=1))[0])
            d = x[b] - x[a]
            gap = np.linalg.norm(d) - 2 * R
            f = fn * d / np.linalg.norm(d)
            rows.append([b + 1, a + 1, phase, gap, fn, 0.5 if fn == 0 else 0, 0, 0, 0, 0,
                         0, 0, 0, 0, 0, 0, *f, *d])
    rows.append([1, 27, 0, 5e-3] + [0] * 18)
    return x, np.array(rows, dtype=float)


def write_dumps(folder):
    head = ("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {}\n{}\nITEM: BOX BOUNDS mm mm mm\n"
            "-1e-3 5e-3\n-1e-3 5.2e-3\n-1e-3 5e-3\n")
    for k, step in enumerate(DUMP_STEPS):
        x, rows = lattice(k)
        with open(folder / f"particles.{step}.dump", "w") as fh:
            fh.write(head.format(step, "ATOMS", len(x)) +
                     "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz\n")
            for i, xi in enumerate(x):
                fh.write(f"{i + 1} {1 + i % 4} {R!r} " + " ".join(repr(float(v)) for v in xi) + " 0 0 0 0 0 0\n")
        with open(folder / f"contacts.{step}.dump", "w") as fh:
            fh.write(head.format(step, "ENTRIES", len(rows)) + f"ITEM: ENTRIES {CONTACT_COLS}\n")
            fh.writelines(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)


def write_run(runs, name, test):
    """A run folder as the decks write it: thermo.txt every 25 steps, dumps every 100."""
    folder = runs / name
    folder.mkdir(parents=True)
    step = np.arange(0, 325, 25)
    t = step / step[-1]
    if test == "drained":
        ea = 0.05 * t
        q = 150e3 * np.sin(np.pi * t) + 50e3 * t         # peak inside the run
        s3 = np.full_like(t, P0)
        szz, sxx = s3 + q, s3
        ev = 0.01 * np.sin(np.pi * t)
        cycle = None
    else:
        ea = 0.005 * (2 / np.pi) * np.arcsin(np.sin(2 * np.pi * 2 * t))   # 2 cycles
        p = P0 * (1 - 0.4 * t)
        q = 40e3 * np.sin(2 * np.pi * 2 * t)
        sxx, szz = p - q / 3, p + 2 * q / 3
        ev = np.zeros_like(t)
        cycle = np.minimum(np.floor(2 * t), 1) + 1
    p = (2 * sxx + szz) / 3
    q = szz - sxx
    e = 0.62 - 0.01 * t
    cols = [step, step * 1e-6, ea, ev, sxx, sxx, szz, p, q, e, np.full_like(t, 2e-3),
            -ea / 2, -ea / 2, np.full_like(t, 18), np.full_like(t, 18), np.full_like(t, 18),
            np.full_like(t, 30), np.full_like(t, 4.0), 1.5 + t, 1.5 - t,
            0.2 * t, -1.5 + t, 1.5 - t]
    header = THERMO_COLS
    if cycle is not None:
        cols.append(cycle)
        header += " cycle"
    # a run boundary written twice (the next run's first output repeats the step)
    lines = [f"# {header}"] + [" ".join(f"{v:.10g}" for v in row) for row in zip(*cols)]
    lines.insert(6, lines[5])
    (folder / "thermo.txt").write_text("\n".join(lines) + "\n")
    (folder / "log.lammps").write_text("LAMMPS (22 Jul 2025)\n")
    write_dumps(folder)
    return folder


@pytest.fixture()
def runs(tmp_path):
    d = tmp_path / "demo"
    write_run(d, "triaxial_drained", "drained")
    write_run(d, "cyclic", "cyclic")
    (d / "samples").mkdir()
    (d / "samples" / "quick_registry_walls_p100e3.json").write_text(json.dumps(
        {"N": 27, "e": 0.62, "p": 1.001e5, "Zm": 4.0, "fine_fraction": 0.5}))
    return d


EXPECTED_PLOTS = [f"triaxial_drained_{k}.png" for k in
                  ("q_ea", "ev_ea", "q_p", "e_logp", "zm_ea", "a_ea", "network")] + \
                 [f"cyclic_{k}.png" for k in ("q_ea", "q_p", "du_n")]


def test_postprocessing_makes_tables_plots_readme(runs, capsys):
    assert demo.main(["--skip-lammps", "--runs", str(runs), "--no-progress"]) == 0
    out = capsys.readouterr().out
    plots = sorted(p.name for p in (runs / "plots").iterdir())
    assert plots == sorted(EXPECTED_PLOTS)
    assert all((runs / "plots" / p).stat().st_size > 5000 for p in plots)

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
    assert cyclic["n_cycles"].iloc[-1] == pytest.approx(2.0, abs=1e-6)
    assert cyclic["cycle"].max() == 2

    readme = (runs / "README.md").read_text()
    for name in EXPECTED_PLOTS:
        assert f"`plots/{name}`" in readme
    for name in ("triaxial_drained/table.csv", "cyclic/table.csv", "triaxial_drained/thermo.txt",
                 "triaxial_drained/particles.*.dump", "cyclic/contacts.*.dump",
                 "samples/quick_registry_walls_p100e3.json"):
        assert f"`{name}`" in readme
    assert "4 files: particle dumps" in readme
    # key numbers: peak q, final e, cycles, final p'/p0 — the same in the README and on stdout
    q = drained["q"].to_numpy()
    assert f"{q.max() / 1e3:.1f} kPa" in readme
    assert f"final e | {drained['e'].iloc[-1]:.4f}" in readme
    assert "| cyclic | number of cycles | 2 " in readme
    assert f"final p'/p0 | {cyclic['p'].iloc[-1] / cyclic['p'].iloc[0]:.3f}" in readme
    for line in readme.splitlines():
        if line.startswith("| ") or line.startswith("- `"):
            assert line in out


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
