"""Bad input: one line naming file, frame and line; exit status 2; no output left behind."""
import gzip
import pathlib
import re
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import pytest

from tropdem_post import cli

HEADER = "ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF {what}\n{n}\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
ATOMS = "ITEM: ATOMS id type radius x y z\n1 1 0.1 0.2 0.2 0.2\n2 1 0.1 0.39 0.2 0.2\n"
CONTACT_COLS = "id1 id2 phase gap fn fx fy fz dx dy dz"
ENTRY = "1 2 1 -0.01 5.0 -5.0 0 0 -0.19 0 0\n"


def particles(step, rows=ATOMS):
    return HEADER.format(step=step, what="ATOMS", n=2) + rows


def contacts(step, cols=CONTACT_COLS, row=ENTRY):
    return HEADER.format(step=step, what="ENTRIES", n=1) + f"ITEM: ENTRIES {cols}\n" + row


def run_table(tmp_path, capsys, p_text=None, c_text=None, gz=False):
    """Run ``table`` on the given dump texts; return (status, stderr, output dir listing)."""
    args = []
    for flag, text, name in (("-p", p_text, "p.dump"), ("-c", c_text, "c.dump")):
        if text is not None:
            path = tmp_path / name
            if isinstance(text, bytes):
                path.write_bytes(text)
            else:
                with (gzip.open if gz else open)(path, "wt") as fh:
                    fh.write(text)
            args += [flag, str(path)]
    out = tmp_path / "out"
    out.mkdir()
    status = cli.main(["table", *args, "-o", str(out / "run.csv"), "--no-progress"])
    return status, capsys.readouterr().err, sorted(p.name for p in out.iterdir())


def located(err, path, frame, line):
    """The message is one line: ``tropdem-post: error: <file>: frame <k> (line <n>): <what>``."""
    assert err.count("\n") == 1 and "Traceback" not in err
    m = re.fullmatch(rf"tropdem-post: error: {re.escape(str(path))}: frame (\d+) \(line (\d+)\): (.+)\n", err)
    assert m, err
    assert (int(m.group(1)), int(m.group(2))) == (frame, line), err
    return m.group(3)


def test_truncated_last_frame(tmp_path, capsys):
    text = particles(0) + particles(100)[:-len("2 1 0.1 0.39 0.2 0.2\n")]
    status, err, left = run_table(tmp_path, capsys, p_text=text)
    # frame 1 starts at line 12; its row count is on line 15, its last line is 21
    what = located(err, tmp_path / "p.dump", 1, 21)
    assert status == 2 and left == []
    assert "truncated frame: 2 rows announced at line 15, the file ends after 1" in what


def test_row_cut_mid_line_is_truncation_not_data(tmp_path, capsys):
    text = particles(0)[:-len("2 0.2\n")]                    # "2 1 0.1 0.39 0." has 5 numbers
    status, err, left = run_table(tmp_path, capsys, p_text=text)
    assert "truncated frame" in located(err, tmp_path / "p.dump", 0, 11)
    assert status == 2 and left == []


def test_truncated_gzip(tmp_path, capsys):
    whole = gzip.compress((particles(0) + particles(100)).encode())
    status, err, left = run_table(tmp_path, capsys, p_text=whole[:-12])
    assert status == 2 and left == []
    m = re.fullmatch(rf"tropdem-post: error: {re.escape(str(tmp_path / 'p.dump'))}: frame 1 "
                     r"\(line \d+\): truncated frame.*\n", err)
    assert m, err


def test_missing_columns_are_listed_with_the_deck_line(tmp_path, capsys):
    c_text = contacts(0, cols="id1 id2 phase fx fy fz dx dy dz", row="1 2 1 -5.0 0 0 -0.19 0 0\n")
    status, err, left = run_table(tmp_path, capsys, p_text=particles(0), c_text=c_text)
    what = located(err, tmp_path / "c.dump", 0, 9)           # the ITEM: ENTRIES line
    assert status == 2 and left == []
    assert what.startswith("missing columns gap, fn; needed: " + CONTACT_COLS)
    assert "'dump <ID> all local" in what


def test_particle_and_contact_timesteps_must_match(tmp_path, capsys):
    status, err, left = run_table(tmp_path, capsys, p_text=particles(0) + particles(1000),
                                  c_text=contacts(0) + contacts(500))
    what = located(err, tmp_path / "c.dump", 1, 12)          # frame 1's timestep value
    assert status == 2 and left == []
    assert what == f"timestep 500 does not match timestep 1000 of particle frame 1 in {tmp_path / 'p.dump'}"


def test_contact_dump_with_fewer_frames(tmp_path, capsys):
    status, err, left = run_table(tmp_path, capsys, p_text=particles(0) + particles(1000),
                                  c_text=contacts(0))
    assert "the contact dump ends earlier" in located(err, tmp_path / "p.dump", 1, 13)
    assert status == 2 and left == []


@pytest.mark.parametrize("gz", [False, True])
def test_empty_file(tmp_path, capsys, gz):
    status, err, left = run_table(tmp_path, capsys, p_text="", gz=gz)
    assert located(err, tmp_path / "p.dump", 0, 1) == "empty file: no 'ITEM: TIMESTEP' found"
    assert status == 2 and left == []


def test_bad_phase_value_points_at_its_row(tmp_path, capsys):
    c_text = contacts(0, row=ENTRY.replace("1 2 1 ", "1 2 7 "))
    status, err, left = run_table(tmp_path, capsys, p_text=particles(0), c_text=c_text)
    assert located(err, tmp_path / "c.dump", 0, 10) == "phase 7 is not 0, 1 or 2"
    assert status == 2 and left == []


def test_missing_file(tmp_path, capsys):
    assert cli.main(["table", "-p", str(tmp_path / "nope"), "-o", str(tmp_path / "t.csv")]) == 2
    assert capsys.readouterr().err == f"tropdem-post: error: {tmp_path / 'nope'}: no such file\n"
    assert list(tmp_path.iterdir()) == []


def test_plot_of_a_missing_column_writes_nothing(tmp_path, capsys):
    table = tmp_path / "t.csv"
    table.write_text("step,ea\n0,0.0\n1,0.01\n")
    out = tmp_path / "figs"
    assert cli.main(["plot", str(table), "--kind", "q-ea", "-o", str(out)]) == 2
    assert capsys.readouterr().err == (f"tropdem-post: error: {table}: column 'q' is missing "
                                       "or empty; it is needed for this plot\n")
    assert not out.exists() or list(out.iterdir()) == []


def test_a_directory_or_a_binary_file_given_as_a_text_file(tmp_path, capsys):
    (tmp_path / "run").mkdir()
    out = str(tmp_path / "t.csv")
    assert cli.main(["table", "-t", str(tmp_path / "run"), "-o", out]) == 2
    err = capsys.readouterr().err
    assert f"{tmp_path / 'run'}: is a directory, not a thermo table" in err
    assert "tropdem-post report" in err
    assert cli.main(["table", "-p", str(tmp_path / "run"), "-o", out]) == 2
    assert "is a directory, not a LAMMPS text dump" in capsys.readouterr().err
    binary = tmp_path / "ckpt.100.restart"
    binary.write_bytes(b"LammpS RestartT\x00\x01\x02" + bytes(range(256)))
    assert cli.main(["table", "-c", str(binary), "-o", out]) == 2
    assert capsys.readouterr().err == (f"tropdem-post: error: {binary}: (line 1): binary file, "
                                       "not a LAMMPS text dump (a LAMMPS restart or other "
                                       "binary output?)\n")
    assert cli.main(["table", "-t", str(binary), "-o", out]) == 2
    assert "binary file, not a thermo table" in capsys.readouterr().err
    assert cli.main(["plot", str(binary), "-o", str(tmp_path)]) == 2
    assert "binary file, not a CSV table" in capsys.readouterr().err
    assert not (tmp_path / "t.csv").exists()


def test_parquet_without_pyarrow_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    import importlib.util
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *a: None if name == "pyarrow" else real(name, *a))
    (tmp_path / "th.csv").write_text("step,ea\n0,0\n1,0.1\n")
    assert cli.main(["table", "-t", str(tmp_path / "th.csv"), "-o", str(tmp_path / "t.parquet")]) == 2
    err = capsys.readouterr().err
    assert "writing Parquet needs pyarrow, which is not installed: pip install '.[parquet]'" in err
    assert "pyarrow==26.0.1" in err and not (tmp_path / "t.parquet").exists()
    (tmp_path / "x.parquet").write_bytes(b"PAR1")
    assert cli.main(["plot", str(tmp_path / "x.parquet"), "-o", str(tmp_path)]) == 2
    assert "reading Parquet needs pyarrow" in capsys.readouterr().err
    # CSV is written alone, without complaint
    assert cli.main(["table", "-t", str(tmp_path / "th.csv"), "-o", str(tmp_path / "t.csv")]) == 0
    assert not (tmp_path / "t.parquet").exists()


def test_parquet_round_trip_when_pyarrow_is_installed(tmp_path):
    pytest.importorskip("pyarrow", reason="pyarrow (the optional extra 'parquet') not installed")
    import pandas as pd
    (tmp_path / "th.csv").write_text("step,ea\n0,0\n1,0.1\n")
    assert cli.main(["table", "-t", str(tmp_path / "th.csv"), "-o", str(tmp_path / "t.csv")]) == 0
    a, b = pd.read_csv(tmp_path / "t.csv"), pd.read_parquet(tmp_path / "t.parquet")
    pd.testing.assert_frame_equal(a, b, check_dtype=False)


def test_plot_without_a_common_row_writes_nothing(tmp_path, capsys):
    """ea only at some rows, q only at others (e.g. strains missing at dump frames): no row has
    both, so there is nothing to plot — an error, not an empty figure."""
    table = tmp_path / "t.csv"
    table.write_text("step,ea,q,p,e\n0,0.0,,,\n1,,5.0,-1.0,0.7\n")
    out = tmp_path / "figs"
    assert cli.main(["plot", str(table), "--kind", "q-ea", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert err == f"tropdem-post: error: {table}: no row has both 'ea' and 'q': nothing to plot\n"
    # a log axis needs p > 0
    assert cli.main(["plot", str(table), "--kind", "e-logp", "-o", str(out)]) == 2
    assert "no row has both 'p' > 0 and 'e'" in capsys.readouterr().err
    # 'all' skips kinds without data and fails when none is left
    table.write_text("step,ea,q,p,e\n0,0.0,,,\n1,,5.0,,0.7\n")
    assert cli.main(["plot", str(table), "-o", str(out)]) == 2
    assert "nothing plotted" in capsys.readouterr().err
    assert not out.exists() or list(out.iterdir()) == []


WALL_ATOMS = ("ITEM: ATOMS id type radius x y z wfx wfy wfz wvxx wvxy wvxz wvyx wvyy wvyz wvzx "
              "wvzy wvzz nwall\n1 1 0.1 0.2 0.2 0.2 0 0 0 0 0 0 0 0 0 0 0 0 0\n"
              "2 1 0.1 0.39 0.2 0.2 0 0 0 0 0 0 0 0 0 0 0 0 0\n")


def test_wall_cell_frames_need_the_thermo_volume(tmp_path, capsys):
    """A wall-cell particle dump's box is not the cell: without the thermo volume nothing that
    depends on it is reported."""
    status, err, files = run_table(tmp_path, capsys, particles(0, WALL_ATOMS), contacts(0))
    assert status == 2 and files == []
    what = located(err, tmp_path / "p.dump", 0, 1)
    assert "wall-cell frame" in what and "-t thermo.txt" in what


def test_frame_without_its_thermo_row_is_an_error(tmp_path, capsys):
    """Strains come from the thermo row of each frame's step: a frame without one is bad input
    (not a NaN in the table)."""
    (tmp_path / "p.dump").write_text(particles(0) + particles(10))
    (tmp_path / "th.txt").write_text("# step ea ev volume\n0 0 0 1.0\n5 0.01 0.0 1.0\n")
    out = tmp_path / "out.csv"
    status = cli.main(["table", "-p", str(tmp_path / "p.dump"), "-t", str(tmp_path / "th.txt"),
                       "--volume-from", "box", "-o", str(out), "--no-progress"])
    assert status == 2 and not out.exists()
    err = capsys.readouterr().err
    assert "no thermo 'ea' at step 10 (frame 1)" in err, err


# ------------------------------------------------ run folders: bad files and bad options (issue 24)

from tests.helpers.runfolders import write_run  # noqa: E402


def one_line(err):
    assert err.count("\n") == 1 and "Traceback" not in err and err.startswith("tropdem-post: error: "), err
    return err


def test_thermo_row_cut_short_names_its_line(tmp_path, capsys):
    folder = write_run(tmp_path / "runs", "drained")
    thermo = folder / "thermo.txt"
    lines = thermo.read_text().splitlines()
    lines[-1] = " ".join(lines[-1].split()[:-3])
    thermo.write_text("\n".join(lines) + "\n")
    assert cli.main(["table", str(folder), "--no-progress"]) == 2
    err = one_line(capsys.readouterr().err)
    n = len(lines[0].lstrip("#").split())
    assert f"{thermo}: (line {len(lines)}): a row of {n - 3} values, the header names {n} columns" in err
    assert not (folder / "table.csv").exists()


def test_nan_volume_of_a_frame_row_names_its_line(tmp_path, capsys):
    folder = write_run(tmp_path / "runs", "drained")
    thermo = folder / "thermo.txt"
    lines = thermo.read_text().splitlines()
    (k,) = [k for k, ln in enumerate(lines) if ln.split()[0] == "100"][:1]
    lines[k] = lines[k] + " nan"
    lines[0] += " volume"
    for j in range(1, len(lines)):
        if j != k:
            lines[j] += " 1e-4"
    thermo.write_text("\n".join(lines) + "\n")
    assert cli.main(["table", str(folder), "--no-progress"]) == 2
    err = one_line(capsys.readouterr().err)
    assert f"{thermo}: (line {k + 1}): nan in column volume: not a finite number" in err


def test_a_dump_given_as_the_thermo_table(tmp_path, capsys):
    folder = write_run(tmp_path / "runs", "drained")
    dump = folder / "particles.0.dump"
    assert cli.main(["table", "-t", str(dump), "-o", str(tmp_path / "t.csv")]) == 2
    err = one_line(capsys.readouterr().err)
    assert f"{dump}: (line 1): a LAMMPS dump file, not thermo output" in err
    assert not (tmp_path / "t.csv").exists()


@pytest.mark.parametrize("args, words", [
    (["network", "{run}", "--slab", "-1", "-o", "{out}/n.png"], "--slab -1: must be > 0"),
    (["network", "{run}", "--slab", "0", "-o", "{out}/n.png"], "--slab 0: must be > 0"),
    (["forces", "{run}", "--bins", "0", "-o", "{out}/f.png"], "--bins 0: must be >= 1"),
    (["table", "-t", "{run}/thermo.txt", "--test", "cyclic", "--cycle-amplitude", "-1", "-o",
      "{out}/t.csv"], "--cycle-amplitude -1: must be > 0"),
    (["table", "-t", "{run}/thermo.txt", "--test", "cyclic", "--cycle-period", "0", "-o",
      "{out}/t.csv"], "--cycle-period 0: must be > 0"),
])
def test_bad_option_values_are_refused(tmp_path, capsys, args, words):
    folder = write_run(tmp_path / "runs", "drained")
    out = tmp_path / "out"
    out.mkdir()
    assert cli.main([a.format(run=folder, out=out) for a in args]) == 2
    assert words in one_line(capsys.readouterr().err)
    assert list(out.iterdir()) == []


def test_test_kind_against_the_summary(tmp_path, capsys):
    """--test cyclic on a drained run (its summary says drained): refused, not '0 cycles'."""
    folder = write_run(tmp_path / "runs", "drained", name="dr", summary={"test": "drained"})
    assert cli.main(["report", str(folder), "--test", "cyclic", "--no-progress"]) == 2
    err = one_line(capsys.readouterr().err)
    assert f"{folder / 'summary.json'}: --test cyclic: the run is a drained test" in err
    assert not (folder / "README.md").exists()
