"""Runs without surprises, on the quick preset: samples reused and never replaced,
unknown options refused, signals that stop the run cleanly, resume, no plugin warnings."""
import os
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from tropdem_post.thermo import read_thermo
from decks_helpers import DECKS, deck_cmd, deck_head, run_deck, summary, thermo
from lmprun import BIN, LMP, MPIRUN, engine_env, lmp_command, wheel_only

ENV = {"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}


def samples(runs):
    return sorted((runs / "samples").glob("quick_*.restart"))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    runs = tmp_path_factory.mktemp("runs") / "runs"
    run_deck("prepare", runs)
    return runs


def errors(proc):
    return [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]


# ------------------------------------------------------------------ 1. samples

def test_lab_deck_reuses_the_sample(runs):
    (sample,) = samples(runs)
    before = sample.stat().st_mtime_ns
    out = run_deck("triaxial_undrained", runs, name="reuse").stdout
    assert "preparing it" not in out and "tropdem_packing" not in out
    assert sample.stat().st_mtime_ns == before
    assert summary(runs / "reuse" / "summary.json")["sample"] == str(sample)


def sample_name(tmp_path, **variables):
    """The sample name a deck uses with these options (the deck's start only: no simulation)."""
    script = tmp_path / "in.name"
    script.write_text(deck_head() + "print \"SAMPLE ${sample_name}\"\n")
    variables.setdefault("preset", "quick")
    cmd = [str(LMP), "-in", str(script), "-log", "none", "-nocite"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    out = subprocess.run(cmd, cwd=tmp_path, env=engine_env(ENV), capture_output=True, text=True).stdout
    return next(ln.split()[1] for ln in out.splitlines() if ln.startswith("SAMPLE "))


def test_sample_name_holds_every_parameter(runs, tmp_path):
    """The key in the name changes with every parameter of the preparation (not with the
    spelling of a number); NAME.key lists them."""
    (sample,) = samples(runs)
    assert sample_name(tmp_path) == sample.stem
    listing = sample.with_suffix(".key").read_text()
    for name in ("preset", "phase", "cell", "p0", "grading", "N", "seed", "overlaps",
                 "mu_comp", "target_e", "margin", "emod_c", "f0", "relax_max"):
        assert f"\n{name} " in listing, name
    assert sample_name(tmp_path, p0="1e5") == sample_name(tmp_path, p0="100e3")
    grading = tmp_path / "grading.txt"
    grading.write_text((DECKS / "grading" / "loguniform_4-40mm.txt").read_text() + "\n")
    names = {sample.stem}
    for v in ({"seed": 7}, {"overlaps": 100}, {"target_e": 0.9}, {"mu_comp": 0.3}, {"N": 300},
              {"p0": 2e5}, {"phase": "coarse"}, {"cell": "periodic"}, {"preset": "paper"},
              {"grading": grading}, {"ratio": 3}, {"margin": 1e-4}, {"mu_f": 0.5}):
        names.add(sample_name(tmp_path, **v))
    assert len(names) == 14, names


def test_named_sample(runs):
    run_deck("prepare", runs, sample="mine", seed=99)
    assert (runs / "samples" / "mine.restart").is_file()
    assert (runs / "samples" / "mine.key").is_file()
    assert not list((runs / "samples").glob("*.lock"))
    s = run_deck("triaxial_undrained", runs, name="with_mine", sample="mine")
    assert "preparing it" not in s.stdout
    assert summary(runs / "with_mine" / "summary.json")["sample"].endswith("mine.restart")


def test_concurrent_runs_prepare_the_sample_once(tmp_path):
    """Two decks started at once on a missing sample (one on 2 MPI ranks): one prepares it, the
    other waits for it; both then use the same sample."""
    runs = tmp_path / "runs"
    a = subprocess.Popen(deck_cmd("cyclic", runs, name="a", cycles=1), cwd=tmp_path, env=engine_env(ENV),
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    b = subprocess.Popen(deck_cmd("cyclic", runs, nprocs=2, name="b", cycles=1), cwd=tmp_path,
                         env=engine_env(ENV), stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = [p.communicate(timeout=600)[0] for p in (a, b)]
    assert a.returncode == 0 and b.returncode == 0, out
    assert sum(o.count("tropdem_packing:") for o in out) == 1
    # when both found the sample missing, the second one waited for the first's lock or found
    # the sample there once it had the lock; a run started late may find the sample written
    # already and never start preparing it (timing, e.g. on a quiet machine)
    if sum("not found: preparing it" in o for o in out) == 2:
        assert sum("waiting for it" in o or "not prepared again" in o for o in out) == 1
    (sample,) = samples(runs)
    assert summary(runs / "a" / "summary.json")["sample"] == str(sample)
    assert summary(runs / "b" / "summary.json")["sample"] == str(sample)
    assert not list((runs / "samples").glob("*.lock"))


# ------------------------------------------------------------------ 2. options

@pytest.mark.parametrize("var, value, words", [
    ("amplitdue", "0.002", "did you mean amplitude?"),
    ("P0", "1e5", "did you mean p0?"),
    ("p0", "abc", "not a number"),
    ("cycles", "many", "not a number"),
    ("name", "my-run", "only hold letters, digits and '_'"),
    ("sample", "e0.71", "only hold letters, digits and '_'"),
])
def test_unknown_or_non_numeric_option_is_refused(tmp_path, var, value, words):
    proc = run_deck("cyclic", tmp_path / "runs", check=False, **{var: value})
    assert proc.returncode != 0
    err = errors(proc)
    assert err and f"-var {var}" in err[0] and words in err[0], proc.stdout[-1500:]
    assert "Setting up Verlet run" not in proc.stdout
    assert not (tmp_path / "runs").exists()


def test_options_come_from_the_defaults_files():
    """The known options are the 'variable NAME index' lines of the defaults and presets, and
    every -var the documentation and the decks' headers mention is one of them."""
    import re
    root = DECKS.parent
    declared = set()
    for f in ("defaults.in", "preset_paper.in", "preset_quick.in"):
        declared |= set(re.findall(r"^variable\s+(\w+)\s+index", (DECKS / "common" / f).read_text(), re.M))
    assert {"name", "overwrite", "sample", "resume", "runs", "deckdir"} <= declared
    docs = [root / "README.md", DECKS / "README.md"] + sorted((root / "docs").glob("*.md")) + sorted(DECKS.glob("*.in"))
    mentioned = set()
    for path in docs:
        mentioned |= set(re.findall(r"-var (\w+) ", path.read_text()))
    assert mentioned and mentioned - {"NAME"} <= declared, mentioned - declared


def test_a_run_does_not_replace_another(runs):
    run_deck("cyclic", runs, name="once", cycles=1)
    first = (runs / "once" / "thermo.txt").read_text()
    proc = run_deck("cyclic", runs, check=False, name="once", cycles=1, amplitude=0.002)
    assert proc.returncode != 0 and "overwrite yes" in errors(proc)[0]
    assert (runs / "once" / "thermo.txt").read_text() == first
    run_deck("cyclic", runs, name="once", cycles=1, amplitude=0.002, overwrite="yes")
    assert np.abs(thermo(runs / "once" / "thermo.txt")["ea"]).max() == pytest.approx(0.002, rel=0.02)


# ------------------------------------------------------------------ 3. signals, 4. resume

def wait_for(path, proc, timeout=300):
    t0 = time.time()
    while not path.exists():
        assert proc.poll() is None, "the run ended before the file appeared"
        assert time.time() - t0 < timeout
        time.sleep(0.02)


def live(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    st = Path(f"/proc/{pid}/stat")
    return not (st.exists() and st.read_text().split()[2] == "Z")


def lammps_processes(marker):
    """Processes whose command line holds ``marker``."""
    pids = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if marker in (d / "cmdline").read_bytes().decode(errors="replace"):
                    pids.append(int(d.name))
            except OSError:
                pass
    return [p for p in pids if live(p)]


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 2])
def test_signal_to_the_started_process_stops_the_run(runs, nprocs):
    """SIGTERM to the process the user started (the wheel's lmp, or mpirun): the simulation
    stops (no process left), writes a checkpoint of that step and exits 3; -var resume yes
    then completes the run with every row once and a single header."""
    name = f"sig{nprocs}"
    ref = f"ref{nprocs}"
    run_deck("cyclic", runs, name=ref, damping=0)
    cmd = deck_cmd("cyclic", runs, nprocs=nprocs, name=name, damping=0)
    assert cmd[0] in (str(LMP), str(MPIRUN))
    proc = subprocess.Popen(cmd, cwd=runs.parent, env=engine_env(ENV), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    rundir = runs / name
    wait_for(rundir / "ckpt.6000.restart", proc)
    proc.send_signal(signal.SIGTERM)
    out = proc.communicate(timeout=120)[0]
    assert proc.returncode == 3, out[-2000:]
    assert "stopped by signal 15" in out
    time.sleep(0.5)
    assert lammps_processes(str(rundir)) == [], "a LAMMPS process survived the signal"
    assert not (rundir / "summary.json").exists()
    stop = max(int(p.name.split(".")[1]) for p in rundir.glob("ckpt.*.restart"))
    assert stop > 6000
    run_deck("cyclic", runs, nprocs=nprocs, name=name, resume="yes", damping=0)
    text = (rundir / "thermo.txt").read_text().splitlines()
    assert sum(ln.startswith("#") for ln in text) == 1 and text[0].startswith("# step")
    a, b = thermo(runs / ref / "thermo.txt"), thermo(rundir / "thermo.txt")
    # the same rows as the uninterrupted run; its end is where the strain-halted legs stop,
    # which round-off (another rank count, a restart) may move by a step
    end_a, end_b = a["step"][-1], b["step"][-1]
    assert abs(end_a - end_b) <= 10, (end_a, end_b)
    common = min(end_a, end_b)
    assert np.array_equal(a["step"][a["step"] < common], b["step"][b["step"] < common])
    log = read_thermo(rundir / "log.lammps")
    assert log["step"].is_unique and log["step"].is_monotonic_increasing
    assert log["step"].iloc[-1] == end_b


def test_killed_and_resumed_log_is_readable(runs, tmp_path):
    """SIGKILL (no clean stop) then resume: tropdem-post reads the log (all steps once) and
    thermo.txt has one header."""
    cmd = deck_cmd("cyclic", runs, name="hard")
    proc = subprocess.Popen(cmd, cwd=runs.parent, env=engine_env(ENV), stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    wait_for(runs / "hard" / "ckpt.8000.restart", proc)
    time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    run_deck("cyclic", runs, name="hard", resume="yes")
    text = (runs / "hard" / "thermo.txt").read_text().splitlines()
    assert sum(ln.startswith("#") for ln in text) == 1
    out = tmp_path / "table.csv"
    post = subprocess.run([str(BIN / "tropdem-post"), "table", "-t",
                           str(runs / "hard" / "log.lammps"), "-o", str(out)],
                          capture_output=True, text=True)
    assert post.returncode == 0, post.stderr
    steps = np.loadtxt(out, delimiter=",", skiprows=1, usecols=0)
    rows = thermo(runs / "hard" / "thermo.txt")["step"]
    assert np.unique(steps).size == steps.size and steps[0] == 0 and steps[-1] == rows[-1]
    assert steps.size >= rows.size - 1


def test_resume_without_checkpoint_leaves_nothing(runs):
    proc = run_deck("cyclic", runs, check=False, name="never_ran", resume="yes")
    assert proc.returncode != 0
    assert "no checkpoint" in errors(proc)[0] and "never_ran" in errors(proc)[0]
    assert not (runs / "never_ran").exists()



# the lab decks on short paths (quick preset), without local damping (its sign(v) amplifies
# round-off fastest), and the checkpoint to resume from, mid-test: the drained one inside its
# unload-reload loop (0.01 -> 0.006), the cyclic one in its second leg (A -> -A), the
# oedometer before its load reversal (step 3753)
RESUMED = {
    "triaxial_drained": ({"ea_max": 0.015, "loop1": 0.01}, 2000),
    "triaxial_undrained": ({"ea_max": 0.012}, 2000),
    "cyclic": ({"cycles": 1}, 2000),
    "oedometer": ({"oedo_max": 3e5, "oedo_strain": 0.01}, 2000),
}


def killed_after(src: Path, dst: Path, ckpt_step: int):
    """``dst``: the run folder ``src`` (a finished run) as a run killed right after it wrote
    its checkpoint of step ``ckpt_step`` leaves it: no later checkpoint, no summary, no
    reversal (oedometer) after that step."""
    shutil.copytree(src, dst)
    (dst / "summary.json").unlink()
    for ckpt in dst.glob("ckpt.*.restart"):
        if int(ckpt.name.split(".")[1]) > ckpt_step:
            ckpt.unlink()
    rev = dst / "reversal.in"
    if rev.exists():
        t_rev = float(rev.read_text().split()[3])
        if t_rev > ckpt_step * summary(src / "summary.json")["dt"]:
            rev.unlink()


def test_killed_after_leaves_what_a_kill_leaves(tmp_path):
    """The helper above: checkpoints up to the kill, no summary; a reversal after it goes."""
    src = tmp_path / "src"
    src.mkdir()
    for n in (2000, 4000, 6000):
        (src / f"ckpt.{n}.restart").write_text("x")
    (src / "summary.json").write_text('{"dt": 1e-3}')
    (src / "reversal.in").write_text("variable t_rev equal 5.0\nvariable s_rev equal 1\n")
    killed_after(src, tmp_path / "a", 4000)
    assert sorted(p.name for p in (tmp_path / "a").iterdir()) == [
        "ckpt.2000.restart", "ckpt.4000.restart"]
    killed_after(src, tmp_path / "b", 6000)
    assert (tmp_path / "b" / "reversal.in").exists()


@pytest.mark.parametrize("deck, cell, nprocs", [
    (d, c, n) for d in RESUMED for c in ("walls", "periodic") for n in (1, 2)
    if not (d == "oedometer" and c == "periodic")
    and (n == 1 or d == "triaxial_drained" or (d, c) == ("cyclic", "periodic"))])
def test_resumed_run_gives_the_rows_of_the_uninterrupted_run(tmp_path, deck, cell, nprocs):
    """Every lab deck, both cells, 1 and 2 MPI ranks: a run killed after a checkpoint and
    resumed (-var resume yes) writes the rows of the uninterrupted run. Up to the checkpoint
    step they are that run's own rows. After it, the wall cell continues to the printed
    digits (10 significant) for the 300 steps compared; the periodic cell within 2e-3 of each
    column's range + 2e-4 of its size (measured: q, p 1e-4 of the range at the first row, up to
    1e-3 by 300 steps; the bug below is 0.7 of the range): a resumed run, as any
    new run command, computes the forces anew at its set-up, after fix deform changed the box
    at the end of the checkpoint step, so it equals the uninterrupted run split into two runs
    there (test_periodic_resume_is_the_run_split_at_the_checkpoint), not the single run.
    Further on that round-off grows chaotically and only the path is compared: each test ends
    where it should (the axial strain follows the current p' in every deck, so it is compared
    like the other columns: a resumed periodic cell that counted the strain before the
    checkpoint twice jumped from eps_a 0.0107 to 0.0214 at the first row)."""
    opts, ckpt = RESUMED[deck]
    runs = tmp_path / "runs"
    kw = dict(opts, cell=cell, damping=0, ckpt_keep=0)       # every checkpoint kept
    run_deck(deck, runs, nprocs=nprocs, name="whole", **kw)
    killed_after(runs / "whole", runs / "resumed", ckpt)
    proc = run_deck(deck, runs, nprocs=nprocs, name="resumed", resume="yes", **kw)
    assert f"(step {ckpt})" in proc.stdout
    text = (runs / "resumed" / "thermo.txt").read_text().splitlines()
    assert sum(ln.startswith("#") for ln in text) == 1
    a, b = thermo(runs / "whole" / "thermo.txt"), thermo(runs / "resumed" / "thermo.txt")
    # the same rows; the end of a test halted by a condition (drained, undrained: ea_max;
    # cyclic: a leg's end; oedometer: legs that end on a stress, p' = oedo_max and sigma_v =
    # p0, which the round-off moves by more steps than a strain: 30 of 9680 seen) may move
    # with the round-off
    end_a, end_b = a["step"][-1], b["step"][-1]
    assert abs(end_a - end_b) <= (10 if deck != "oedometer" else 0.01 * end_a), (end_a, end_b)
    n = int(np.sum(a["step"] < min(end_a, end_b)))
    assert np.array_equal(a["step"][:n], b["step"][:n]), "rows lost or duplicated"
    assert np.unique(b["step"]).size == b["step"].size
    before = a["step"][:n] <= ckpt
    window = a["step"][:n] <= ckpt + 300
    assert window.sum() > before.sum() + 3
    for c in ("ea", "q", "p", "e", "ev", "sxx", "szz"):
        x, y = a[c][:n], b[c][:n]
        assert np.array_equal(x[before], y[before]), c
        size = np.abs(a[c]).max()
        tol = 2e-9 * size + (0 if cell == "walls" else 2e-3 * np.ptp(a[c]) + 2e-4 * size) + 1e-12
        worst = np.abs(x - y)[window].max()
        assert worst <= tol, f"{c}: {worst:.3g} off within 300 steps of the resume (tolerance {tol:.3g})"
    if deck == "triaxial_drained":
        assert b["ea"][-1] == pytest.approx(opts["ea_max"], abs=1e-5)     # to a step
    elif deck == "triaxial_undrained":
        assert b["ea"][-1] == pytest.approx(opts["ea_max"], abs=1e-5)
    elif deck == "cyclic":
        assert b["cycle"][-1] == pytest.approx(opts["cycles"], abs=1e-3)
        legs_a = np.loadtxt(runs / "whole" / "legs.txt", dtype=int)
        legs_b = np.loadtxt(runs / "resumed" / "legs.txt", dtype=int)
        assert np.array_equal(legs_a[:, 1], legs_b[:, 1])
        assert np.abs(legs_a[:, 0] - legs_b[:, 0]).max() <= 10
    else:
        assert b["szz"][-1] == pytest.approx(1e5, rel=0.03)
        # the hold began (fix tropdem/path's legs file: loading, unloading, hold)
        assert np.loadtxt(runs / "resumed" / "legs.txt", dtype=int)[:, 1].tolist() == [0, 1, 2]


def test_resume_mid_ramp_continues_the_ramp(tmp_path):
    """Wall cell, drained: killed after a checkpoint inside the first leg's ramp of the axial
    rate (fix tropdem/path, -var ramp; its start step from the checkpoint), the resumed run writes the
    rows of the uninterrupted one to the printed digits for 300 steps, the ramp's end
    included. (A resume that started the ramp again at the checkpoint would leave the walls
    still there: its strain rate at the first rows after step 100 would be 0 instead of about
    half the leg's.)"""
    runs = tmp_path / "runs"
    kw = dict(ea_max=0.006, ckpt_every=100, ramp=8, damping=0, ckpt_keep=0)
    out = run_deck("triaxial_drained", runs, name="whole", **kw).stdout
    steps = int(re.search(r"rises from 0 over (\d+) steps", out).group(1))
    assert steps > 200                       # the checkpoint at step 100 is inside the ramp
    killed_after(runs / "whole", runs / "resumed", 100)
    proc = run_deck("triaxial_drained", runs, name="resumed", resume="yes", **kw)
    assert "(step 100)" in proc.stdout
    a, b = thermo(runs / "whole" / "thermo.txt"), thermo(runs / "resumed" / "thermo.txt")
    n = min(len(a["step"]), len(b["step"])) - 1
    assert np.array_equal(a["step"][:n], b["step"][:n])
    window = a["step"][:n] <= 100 + 300
    assert (a["step"][:n][window] > steps).any() and (a["step"][:n][window] > 100).sum() > 3
    for c in ("ea", "q", "szz", "ev"):
        size = np.abs(a[c]).max()
        assert np.abs(a[c][:n] - b[c][:n])[window].max() <= 2e-9 * size + 1e-12, c


def test_resume_with_other_options_is_refused(runs):
    """A resume continues the test it was started as: with another option that makes the test
    (here the amplitude, and the thermo rows) it stops with an ERROR naming what changed,
    before any output, and a resume with the run's own options then completes it."""
    run_deck("cyclic", runs, name="keyed", cycles=1, ckpt_keep=0)
    assert "cyclic amplitude 0.005 cycles 1" in (runs / "keyed" / "run.key").read_text()
    killed_after(runs / "keyed", runs / "keyed_killed", 2000)
    rundir = runs / "keyed_killed"
    proc = run_deck("cyclic", runs, check=False, name="keyed_killed", resume="yes", cycles=1,
                    amplitude=0.004, nthermo=200)
    assert proc.returncode == 2
    err = errors(proc)
    assert err and "was started with other options" in err[0], proc.stdout[-1500:]
    assert "amplitude 0.005 -> 0.004" in err[0] and "nthermo 300 -> 200" in err[0]
    assert "cycles" not in err[0]
    assert "Setting up Verlet run" not in proc.stdout
    assert not (rundir / "summary.json").exists()
    run_deck("cyclic", runs, name="keyed_killed", resume="yes", cycles=1)
    a, b = thermo(runs / "keyed" / "thermo.txt"), thermo(rundir / "thermo.txt")
    assert b["cycle"][-1] == pytest.approx(1.0, abs=1e-3)
    assert np.array_equal(a["step"][a["step"] <= 2000], b["step"][b["step"] <= 2000])

def test_periodic_resume_is_the_run_split_at_the_checkpoint(tmp_path):
    """The periodic cell (undrained deck): a run resumed from its checkpoint of step 2000 gives
    the rows, to the printed digits, of the uninterrupted run split into two run commands at
    step 2000 (the same deck with 'run 2000 upto' before its run), every row: the checkpoint
    holds the whole state, and what differs from the single run is the set-up of a new run."""
    decks = tmp_path / "decks"
    shutil.copytree(DECKS, decks)
    deck = decks / "triaxial_undrained.in"
    # the undrained test is one leg (fix tropdem/path, the deck's one run): its run split at step 2000
    one_run = "run ${nsteps_max} upto\n"
    assert deck.read_text().count(one_run) == 1 and re.search(r'path_legs\s+string "strain \$\{ea_max\}"\n', deck.read_text())
    deck.write_text(deck.read_text().replace(one_run, "run 2000 upto\n" + one_run))
    runs = tmp_path / "runs"
    kw = dict(RESUMED["triaxial_undrained"][0], cell="periodic", damping=0, ckpt_keep=0)
    run_deck("triaxial_undrained", runs, name="whole", **kw)
    killed_after(runs / "whole", runs / "resumed", 2000)
    run_deck("triaxial_undrained", runs, name="resumed", resume="yes", **kw)
    split = subprocess.run(lmp_command(["-in", str(deck), "-nocite", "-log", "none", "-var",
                                        "deckdir", str(decks), "-var", "runs", str(runs),
                                        "-var", "preset", "quick", "-var", "name", "split"]
                                       + [w for k, v in kw.items() for w in ("-var", k, str(v))]),
                           cwd=tmp_path, env=engine_env(ENV), capture_output=True, text=True)
    assert split.returncode == 0, split.stdout[-2000:]
    a, b = thermo(runs / "split" / "thermo.txt"), thermo(runs / "resumed" / "thermo.txt")
    assert np.array_equal(a["step"], b["step"])
    for c in ("ea", "q", "p", "e", "sxx", "szz"):
        assert np.allclose(b[c], a[c], rtol=2e-9, atol=1e-12), c
    # and the single run differs from both by more than that after step 2000
    w = thermo(runs / "whole" / "thermo.txt")
    steps, iw, ia = np.intersect1d(w["step"], a["step"], return_indices=True)
    later = steps > 2000
    assert later.sum() > 3 and not np.allclose(w["q"][iw][later], a["q"][ia][later], rtol=2e-9)

# ------------------------------------------------------------------ 6. warnings

def test_no_warning_on_a_normal_run(tmp_path):
    """A lab deck that prepares its sample (which clears LAMMPS in between) prints no warning:
    none of the plugin's commands ('Overriding built-in command style'), none of the decks'."""
    proc = run_deck("cyclic", tmp_path / "runs", cycles=1)
    warnings = [ln for ln in proc.stdout.splitlines() if ln.startswith("WARNING")]
    assert not warnings, warnings


def test_summary_records_the_test_and_its_parameters(runs):
    run_deck("cyclic", runs, name="params", cycles=2, amplitude=0.004)
    s = summary(runs / "params" / "summary.json")
    assert s["run"] == "params" and s["test"] == "cyclic"
    assert s["amplitude"] == 0.004 and s["cycles"] == 2 and s["period"] > 0


@pytest.mark.slow
def test_oedometer_ends_at_p0_and_reports_progress(runs):
    proc = run_deck("oedometer", runs, name="oedo")
    t = thermo(runs / "oedo" / "thermo.txt")
    s = summary(runs / "oedo" / "summary.json")
    assert t["szz"].max() > 0.8e6
    assert abs(t["szz"][-1] / 1e5 - 1) < 0.03                  # back to sigma_v = p0
    assert s["test"] == "oedometer" and s["oedo_max"] == 1e6
    start = next(ln for ln in proc.stdout.splitlines() if "steps from step 0" in ln)
    # the loading ends when p' reaches oedo_max: the steps announced are the estimate (K0 0.5)
    announced = int(start.split(":")[1].split()[0])
    assert 0.5 < announced / s["steps"] < 2 and "time left" in start
    header = next(ln for ln in proc.stdout.splitlines() if ln.split()[:1] == ["Step"] and "v_ea" in ln)
    assert header.split()[-1] == "CPULeft"


@wheel_only("launcher (tropdem-lmp, the lmp script that execs the binary)")
@pytest.mark.parametrize("launcher", ["lmp", "tropdem-lmp"])
def test_launcher_is_the_lammps_process(tmp_path, launcher):
    """The process the user starts becomes the LAMMPS binary itself (exec, same pid), not a
    Python parent of it, so that signals sent to it reach the simulation."""
    (tmp_path / "in.wait").write_text("shell sleep 3\n")
    proc = subprocess.Popen([str(LMP.parent / launcher), "-in", "in.wait", "-log", "none"],
                            cwd=tmp_path, env=ENV, stdout=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        exe = ""
        while time.time() < deadline:
            exe = os.readlink(f"/proc/{proc.pid}/exe")
            if "python" not in Path(exe).name:
                break
            time.sleep(0.05)
        assert Path(exe).name == "lmp" and Path(exe).parent.name == "lammps", exe
    finally:
        proc.wait(timeout=60)
    assert proc.returncode == 0
