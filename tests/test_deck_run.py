"""tropdem_deck run, runkey and finish (the lab decks' run folder, issue 22) in LAMMPS, on
hand-built run folders: the checkpoint a resume continues from (a truncated one skipped), the
rows and frames it keeps, a fresh run's cleanup, the ERRORs of a missing checkpoint, a missing
named sample and a resume with other options, the thermo table's cleanup at the end. No
simulation: the checkpoints are files of a given size that only the choice reads."""
from __future__ import annotations

import subprocess

import pytest

from lmprun import engine_env, lmp_command

ENV = {"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}


def lmp(cwd, script, nprocs=1):
    (cwd / "in.t").write_text(script)
    return subprocess.run(lmp_command(["-in", "in.t", "-log", "none", "-nocite"], nprocs),
                          cwd=cwd, env=engine_env(ENV), stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120)


def errors(proc):
    return [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]


THERMO = "# step a\n0 1\n2000 2\n4000 3\n# step a\n4000 4\n6000 5\n"


@pytest.fixture
def stopped(tmp_path):
    """runs/t as a run killed hard after step 6000 leaves it: checkpoints of 2000 and 4000 (1000
    bytes), of 6000 cut short (300 bytes), the rows and frames to 6000, a second header."""
    run = tmp_path / "runs" / "t"
    run.mkdir(parents=True)
    for step, size in ((2000, 1000), (4000, 1000), (6000, 300)):
        (run / f"ckpt.{step}.restart").write_bytes(b"x" * size)
    for step in (0, 2000, 4000, 6000):
        (run / f"particles.{step}.dump").write_text("p")
        (run / f"contacts.{step}.dump").write_text("c")
    (run / "thermo.txt").write_text(THERMO)
    (run / "legs.txt").write_text("0 0\n")
    (tmp_path / "s.restart").write_text("a sample")
    return run


@pytest.mark.parametrize("nprocs", [1, 2])
def test_resume_takes_the_newest_complete_checkpoint(tmp_path, stopped, nprocs):
    """The 6000 checkpoint is under 9/10 of the 4000 one (300 of 1000 bytes): the resume takes
    4000 (ckpt, ckpt_step on every rank), keeps the rows to 4000 once under one header (the
    4000 row the stopped run wrote first) and the frames to 4000."""
    proc = lmp(tmp_path, "tropdem_deck run runs/t yes no s.restart none\n"
               "if \"${ckpt_step} == 4000\" then \"print 'CKPT ${ckpt} ${rundir}'\"\n", nprocs)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "CKPT runs/t/ckpt.4000.restart runs/t" in proc.stdout
    assert "resuming t from runs/t/ckpt.4000.restart (step 4000)" in proc.stdout
    assert (stopped / "thermo.txt").read_text() == "# step a\n0 1\n2000 2\n4000 3\n"
    frames = sorted(p.name for p in stopped.glob("*.dump"))
    assert frames == [f"{k}.{s}.dump" for k in ("contacts", "particles") for s in (0, 2000, 4000)]
    assert (stopped / "ckpt.6000.restart").exists()          # left there, never read
    assert "resuming t" in (stopped / "log.lammps").read_text()


def test_resume_without_a_checkpoint_changes_nothing(tmp_path, stopped):
    for ckpt in stopped.glob("ckpt.*.restart"):
        ckpt.unlink()
    before = {p.name: p.read_bytes() for p in stopped.iterdir() if p.name != ".claim"}
    proc = lmp(tmp_path, "tropdem_deck run runs/t yes no s.restart none\nprint REACHED\n")
    assert proc.returncode == 2 and "REACHED" not in proc.stdout
    assert errors(proc) == ["ERROR: -var resume yes: no checkpoint of run t in runs/t (nothing "
                            "to resume; run it without -var resume yes)"]
    after = {p.name: p.read_bytes() for p in stopped.iterdir() if p.name != ".claim"}
    assert after == before


def test_fresh_run_removes_the_earlier_outputs(tmp_path, stopped):
    """-var overwrite yes: the outputs of the earlier run go (checkpoints, frames, tables, the
    include files of older decks), other files stay; the log starts in the folder."""
    (stopped / "resume.in").write_text("variable ckpt string x\n")
    (stopped / "notes.txt").write_text("mine\n")
    proc = lmp(tmp_path, "tropdem_deck run runs/t no yes s.restart none\nprint 'RUNDIR ${rundir}'\n")
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "RUNDIR runs/t" in proc.stdout
    assert sorted(p.name for p in stopped.iterdir()) == [".claim", "log.lammps", "notes.txt"]
    assert "RUNDIR runs/t" in (stopped / "log.lammps").read_text()
    again = lmp(tmp_path, "tropdem_deck run runs/t no no s.restart none\n")
    assert again.returncode == 2 and "runs/t holds an earlier run (unfinished)" in errors(again)[0]


def test_missing_named_sample_stops_before_the_folder(tmp_path):
    proc = lmp(tmp_path, "tropdem_deck run runs/u no no samples/mine.restart none\n")
    assert proc.returncode == 2
    assert errors(proc) == ["ERROR: -var sample mine: samples/mine.restart does not exist "
                            "(prepare it with decks/prepare.in -var sample mine, or leave -var "
                            "sample out to have the default one prepared)"]
    assert not (tmp_path / "runs").exists()


def test_missing_default_sample_is_prepared_by_the_given_input(tmp_path):
    """PREPARE is run as an input file when the sample is missing (reprepare no), LAMMPS is
    cleared after it, and the run's own log starts after it."""
    (tmp_path / "prep.in").write_text(
        "print 'PREPARING reprepare=${reprepare}'\nregion b block 0 1 0 1 0 1\n"
        "create_box 1 b\nprint made file s.restart\n")
    proc = lmp(tmp_path, "tropdem_deck run runs/v no no s.restart prep.in\n"
               "region b block 0 1 0 1 0 1\nprint 'AFTER ${rundir}'\n")
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "s.restart not found: preparing it" in proc.stdout
    assert "PREPARING reprepare=no" in proc.stdout
    assert (tmp_path / "s.restart").read_text() == "made\n"
    log = (tmp_path / "runs" / "v" / "log.lammps").read_text()
    assert "AFTER runs/v" in log and "PREPARING" not in log
    second = lmp(tmp_path, "tropdem_deck run runs/w no no s.restart prep.in\n")
    assert "PREPARING" not in second.stdout                  # there now: not prepared again


KEY = "test cyclic amplitude 0.005 cycles 1 nthermo 300"


def test_runkey_written_then_compared(tmp_path):
    """A fresh run writes the key (one line); a resume with the same options passes, one with
    others stops naming each change, one given and one gone."""
    (tmp_path / "runs" / "k").mkdir(parents=True)
    ok = lmp(tmp_path, f"tropdem_deck runkey runs/k no {KEY}\n")
    assert ok.returncode == 0 and (tmp_path / "runs/k/run.key").read_text() == KEY + "\n"
    same = lmp(tmp_path, f"tropdem_deck runkey runs/k yes {KEY}\nprint PASSED\n")
    assert same.returncode == 0 and "PASSED" in same.stdout
    other = lmp(tmp_path, "tropdem_deck runkey runs/k yes test cyclic amplitude 0.004 cycles 1 "
                "ramp 4\nprint PASSED\n", nprocs=2)
    assert other.returncode == 2 and "PASSED" not in other.stdout
    assert errors(other) == ["ERROR: -var resume yes: run k was started with other options "
                             "(amplitude 0.005 -> 0.004, ramp (none) -> 4, nthermo 300 -> "
                             "(none)): resume it with the options it was started with"]
    assert (tmp_path / "runs/k/run.key").read_text() == KEY + "\n"      # unchanged


def test_runkey_of_a_run_from_before_run_key(tmp_path):
    (tmp_path / "runs" / "old").mkdir(parents=True)
    proc = lmp(tmp_path, f"tropdem_deck runkey runs/old yes {KEY}\nprint PASSED\n")
    assert proc.returncode == 0 and "PASSED" in proc.stdout
    assert not (tmp_path / "runs/old/run.key").exists()


def test_finish_leaves_one_header_and_each_row_once(tmp_path):
    (tmp_path / "runs" / "f").mkdir(parents=True)
    (tmp_path / "runs/f/thermo.txt").write_text(THERMO + "6000 6\n")
    proc = lmp(tmp_path, "tropdem_deck finish runs/f\n")
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert (tmp_path / "runs/f/thermo.txt").read_text() == \
        "# step a\n0 1\n2000 2\n4000 3\n6000 5\n"
