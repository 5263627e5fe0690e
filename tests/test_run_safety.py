"""Nothing lost, nothing silently wrong (issue 24): a run folder is claimed by one run at a
time, a finished run is never rewritten by a resume, every option is checked against its
range before anything is written (one table: tropdem_deck's, also in decks/README.md), a
failed preparation leaves no lock and no _prep files, checkpoints are pruned."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import time

import pytest

from decks_helpers import DECKS, deck_cmd, deck_head, run_deck, summary
from lmprun import BIN, engine_env, lmp_command

ENV = {"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}


def errors(proc):
    return [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]


def lmp(tmp_path, script, *variables, name="in.t"):
    """A small input run with the project's lmp: the completed process (output merged)."""
    (tmp_path / name).write_text(script)
    args = ["-in", name, "-log", "none", "-nocite"]
    for k, v in zip(variables[::2], variables[1::2]):
        args += ["-var", k, str(v)]
    return subprocess.run(lmp_command(args), cwd=tmp_path, env=engine_env(ENV),
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=120)


# ------------------------------------------------------------------ 1. the run folder's claim

CLAIM = """tropdem_deck claim ${dir} new no
print "CLAIMED" file ${dir}/log.lammps
shell sleep 0.5
"""


def test_a_run_folder_is_claimed_by_one_run_only(tmp_path):
    """Rounds of 4 starts at once on one fresh folder name (an input that only claims it,
    writes a file and holds it half a second): in every round exactly one claims it, the
    others stop with an ERROR naming the folder (in use, or holding that run's output)."""
    (tmp_path / "in.claim").write_text(CLAIM)
    for k in range(8):
        folder = f"runs/race{k}"
        cmd = lmp_command(["-in", "in.claim", "-log", "none", "-nocite", "-var", "dir", folder])
        procs = [subprocess.Popen(cmd, cwd=tmp_path, env=engine_env(ENV), text=True,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
                 for _ in range(4)]
        outs = [p.communicate(timeout=120)[0] for p in procs]
        won = [o for p, o in zip(procs, outs) if p.returncode == 0]
        assert len(won) == 1, outs
        for p, o in zip(procs, outs):
            if p.returncode != 0:
                assert p.returncode == 2, o
                err = [ln for ln in o.splitlines() if ln.startswith("ERROR")]
                assert err and folder in err[0] and ("in use" in err[0] or "earlier run" in err[0]), o
        assert (tmp_path / folder / "log.lammps").read_text().count("CLAIMED") == 1


def test_two_decks_of_one_name_one_runs(tmp_path):
    """The issue's case: two drained tests of one name started together; one runs, the
    other stops with an ERROR naming the folder, before it writes anything."""
    runs = tmp_path / "runs"
    run_deck("prepare", runs)
    procs = [subprocess.Popen(deck_cmd("triaxial_drained", runs, name="race", ea_max=0.004, **o),
                              cwd=tmp_path, env=engine_env(ENV), text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
             for o in ({}, {"loop_depth": 0})]
    outs = [p.communicate(timeout=600)[0] for p in procs]
    codes = sorted(p.returncode for p in procs)
    assert codes == [0, 2], outs
    loser = outs[[p.returncode for p in procs].index(2)]
    err = [ln for ln in loser.splitlines() if ln.startswith("ERROR")]
    assert err and str(runs / "race") in err[0], loser
    assert "Setting up Verlet run" not in loser
    rows = [ln.split() for ln in (runs / "race" / "thermo.txt").read_text().splitlines()[1:]]
    steps = [int(r[0]) for r in rows]
    assert steps == sorted(set(steps)) and len({len(r) for r in rows}) == 1


def test_a_folder_claimed_but_never_written_is_removed(tmp_path):
    """A run that stops right after its claim (an ERROR, quit) leaves no empty folder."""
    proc = lmp(tmp_path, "tropdem_deck claim ${dir} new no\nquit 2\n", "dir", "runs/x")
    assert proc.returncode == 2
    assert not (tmp_path / "runs" / "x").exists()


def test_a_stopped_run_leaves_its_folder_claimable(tmp_path):
    """The claim is an flock: it goes with its process however that ends (SIGKILL here); the
    next run of that name then finds an earlier (unfinished) run, not a folder in use."""
    (tmp_path / "in.hold").write_text("tropdem_deck claim ${dir} new no\n"
                                      "print x file ${dir}/log.lammps\nshell sleep 60\n")
    proc = subprocess.Popen(lmp_command(["-in", "in.hold", "-log", "none", "-var", "dir",
                                         "runs/k"]), cwd=tmp_path, env=engine_env(ENV),
                            stdout=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    while not (tmp_path / "runs" / "k" / "log.lammps").exists():
        assert time.time() - t0 < 60 and proc.poll() is None
        time.sleep(0.05)
    busy = lmp(tmp_path, "tropdem_deck claim ${dir} new yes\n", "dir", "runs/k")
    assert busy.returncode == 2 and "runs/k is in use by another run" in errors(busy)[0]
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    again = lmp(tmp_path, "tropdem_deck claim ${dir} new no\n", "dir", "runs/k")
    assert again.returncode == 2
    assert "runs/k holds an earlier run (unfinished)" in errors(again)[0]
    assert "resume yes" in errors(again)[0]
    ok = lmp(tmp_path, "tropdem_deck claim ${dir} new yes\nprint OK\n", "dir", "runs/k")
    assert ok.returncode == 0 and "OK" in ok.stdout


# ------------------------------------------------------------------ 2. resume of a finished run

def test_resume_of_a_finished_run_does_nothing(tmp_path):
    """-var resume yes on a finished run (summary.json): exit 0, says so, and every file of the
    run is left as it was (no simulation)."""
    runs = tmp_path / "runs"
    run_deck("triaxial_undrained", runs, name="done", ea_max=0.004)
    folder = runs / "done"
    assert summary(folder / "summary.json")["finished"] == "yes"
    before = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in folder.iterdir()}
    proc = run_deck("triaxial_undrained", runs, name="done", ea_max=0.004, resume="yes")
    assert proc.returncode == 0
    assert "the run is finished (summary.json): nothing to resume, nothing rewritten" in proc.stdout
    assert "Setting up Verlet run" not in proc.stdout
    after = {p.name: (p.stat().st_mtime_ns, p.read_bytes()) for p in folder.iterdir()}
    before.pop(".claim"), after.pop(".claim")
    assert after == before


# ------------------------------------------------------------------ 3. options and their ranges

RANGE_CASES = [
    ("prepare", {"p0": "1e10"}, "-var p0 1e10", "emod_c / 10"),
    ("cyclic", {"amplitude": 2}, "-var amplitude 2", "(0, 0.1]"),
    ("cyclic", {"amplitude": 0}, "-var amplitude 0", "(0, 0.1]"),
    ("cyclic", {"inertial": 5}, "-var inertial 5", "(0, 0.01]"),
    ("cyclic", {"rate_floor": 0}, "-var rate_floor 0", "(0, 1]"),
    ("cyclic", {"rate_floor": -1}, "-var rate_floor -1", "(0, 1]"),
    ("cyclic", {"nframes": 0}, "-var nframes 0", "integer >= 1"),
    ("cyclic", {"nthermo": 0}, "-var nthermo 0", "integer >= 1"),
    ("cyclic", {"cycles": 1.7}, "-var cycles 1.7", "integer >= 1"),
    ("cyclic", {"dtfactor": 3}, "-var dtfactor 3", "(0, 0.5]"),
    ("prepare", {"dtfactor_prep": 0.7}, "-var dtfactor_prep 0.7", "(0, 0.5]"),
    ("triaxial_drained", {"loop_depth": 0.03, "loop1": 0.02}, "-var loop_depth 0.03", "< loop1 = 0.02"),
    ("triaxial_drained", {"ea_max": 0.5, "loop1": 0.2, "loop2": 0.1}, "-var loop2 0.1", "increasing"),
    ("triaxial_drained", {"ea_max": 1.5}, "-var ea_max 1.5", "(0, 1)"),
    ("triaxial_undrained", {"ea_max": 1}, "-var ea_max 1", "(0, 1)"),
    ("oedometer", {"oedo_max": "5e4"}, "-var oedo_max 5e4", "exceed p0"),
    ("oedometer", {"oedo_strain": 0}, "-var oedo_strain 0", "(0, 1)"),
    ("cyclic", {"ckpt_every": 0}, "-var ckpt_every 0", "integer >= 1"),
    ("cyclic", {"N": 1}, "-var N 1", "integer >= 2"),
    ("cyclic", {"cell": "box"}, "-var cell box", "expected walls | periodic"),
    ("prepare", {"target_fine": 0.5, "phase": "coarse"}, "-var target_fine 0.5", "phase registry"),
    ("prepare", {"overlaps": 300}, "-var overlaps 300", "N / 2 = 200"),
    ("cyclic", {"runs": "my runs"}, "-var runs '", "my runs': a path the decks use may not be empty or hold blanks"),
]


@pytest.mark.parametrize("deck, variables, head, words", RANGE_CASES,
                         ids=[f"{d}-{'-'.join(f'{k}={v}' for k, v in o.items())}" for d, o, _, _ in RANGE_CASES])
def test_option_out_of_range_stops_before_anything_is_written(tmp_path, deck, variables, head, words):
    runs = tmp_path / "runs"
    variables = dict(variables)
    if variables.get("runs"):
        runs = tmp_path / variables.pop("runs")
    proc = run_deck(deck, runs, check=False, **variables)
    assert proc.returncode != 0
    err = errors(proc)
    assert err and err[0].startswith(f"ERROR: {head}") and words in err[0], proc.stdout[-1500:]
    assert "Setting up Verlet run" not in proc.stdout
    assert list(tmp_path.iterdir()) == [], list(tmp_path.rglob("*"))


def test_inertial_warning_and_time_step_escape(tmp_path):
    """Above the quasi-static 1e-3 (given with -var) a WARNING and the check goes on; the
    quick preset's own 2e-3 is its documented choice (no word); -var dt_unstable yes lets a
    time-step study go past the stable limit."""
    script = deck_head() + "tropdem_deck check cyclic\nprint CHECKED\n"
    warn = lmp(tmp_path, script, "preset", "paper", "inertial", "2e-3")
    assert warn.returncode == 0 and "CHECKED" in warn.stdout
    assert [ln for ln in warn.stdout.splitlines() if ln.startswith("WARNING")] == [
        "WARNING: -var inertial 2e-3: above 1e-3, the test is no longer quasi-static (the "
        "stresses grow with the strain rate)"]
    quick = lmp(tmp_path, script, "preset", "quick")            # the preset's own 2e-3: no word
    assert quick.returncode == 0 and "WARNING" not in quick.stdout
    study = lmp(tmp_path, script, "preset", "quick", "dtfactor", "0.7", "dt_unstable", "yes")
    assert study.returncode == 0 and "CHECKED" in study.stdout


def test_defaults_of_both_presets_are_in_range(tmp_path):
    script = (deck_head() +
              "".join(f"tropdem_deck check {t}\n" for t in
                      ("prepare", "drained", "undrained", "cyclic", "oedometer")) +
              "print CHECKED\n")
    for preset in ("paper", "quick"):
        proc = lmp(tmp_path, script, "preset", preset)
        assert proc.returncode == 0 and "CHECKED" in proc.stdout, proc.stdout[-1500:]


def test_check_of_an_unknown_test_is_an_error(tmp_path):
    proc = lmp(tmp_path, "tropdem_deck check triaxial\n")
    assert proc.returncode != 0
    assert "tropdem_deck check triaxial: unknown test (expected one of prepare drained" in errors(proc)[0]


def test_option_table_in_decks_readme_is_the_checked_one(tmp_path):
    """decks/README.md holds the table tropdem_deck checks (written by `tropdem_deck ranges`),
    and the table names every option the decks declare."""
    proc = lmp(tmp_path, "tropdem_deck ranges table.md\n")
    assert proc.returncode == 0, proc.stdout[-1500:]
    table = (tmp_path / "table.md").read_text()
    readme = (DECKS / "README.md").read_text()
    m = re.search(r"<!-- options table: tropdem_deck ranges -->\n(.*?)<!-- end of the options table -->",
                  readme, re.S)
    assert m, "decks/README.md: no options table markers"
    assert m.group(1) == table, ("decks/README.md's options table differs from tropdem_deck's; "
                                 "put this between the markers:\n" + table)
    named = set(re.findall(r"^\| `(\w+)` \|", table, re.M))
    declared = set()
    for f in ("defaults.in", "preset_paper.in", "preset_quick.in"):
        declared |= set(re.findall(r"^variable\s+(\w+)\s+index", (DECKS / "common" / f).read_text(), re.M))
    strings = {"deckdir", "runs", "name", "sample", "grading"}    # names and paths (tropdem_deck options)
    assert declared - strings <= named, declared - strings - named
    assert named <= declared, named - declared


@pytest.mark.parametrize("e, p, words", [("-0.98", "1e5", "void ratio e = -0.98"),
                                         ("0", "1e5", "void ratio e = 0"),
                                         ("0.6", "4e4", "p = 4e4 Pa, far from p0")])
def test_unphysical_sample_state_is_an_error(tmp_path, e, p, words):
    proc = lmp(tmp_path, f"tropdem_deck state {e} {p} 1e5\nprint SAVED\n")
    assert proc.returncode == 2 and "SAVED" not in proc.stdout
    assert errors(proc) and words in errors(proc)[0] and "not saved" in errors(proc)[0]
    ok = lmp(tmp_path, "tropdem_deck state 0.6 1.02e5 1e5\nprint SAVED\n")
    assert ok.returncode == 0 and "SAVED" in ok.stdout


# ------------------------------------------------------------------ 4. failed preparations

def test_failed_preparation_leaves_no_lock_and_no_prep_folder(tmp_path):
    """A preparation that stops with an ERROR (here its target_e search) removes its lock and
    its _prep folder; its run folder, never written to, goes too."""
    runs = tmp_path / "runs"
    proc = run_deck("triaxial_undrained", runs, check=False, name="t", N=60, overlaps=10,
                    target_e=5, mu_max=0.45)
    assert proc.returncode == 2 and "target_e" in errors(proc)[0], proc.stdout[-1500:]
    left = sorted(p.relative_to(runs).as_posix() for p in runs.rglob("*"))
    assert left == ["samples"], left


def test_interrupted_preparation_is_taken_over(tmp_path):
    """A lock and _prep files left by a killed preparation (its process gone): the next
    preparation says it takes them over and starts afresh."""
    runs = tmp_path / "runs"
    run_deck("prepare", runs, N=60, overlaps=10, sample="s")
    prep = runs / "samples" / "s_prep"
    (prep / "mu_search.txt").write_text("mu_c search: trial 1 of the killed run\n")
    lock = runs / "samples" / "s.lock"
    lock.mkdir()
    dead = subprocess.Popen(["true"])
    dead.wait()
    (lock / "owner").write_text(f"{dead.pid} {os.uname().nodename}\n")
    proc = run_deck("prepare", runs, N=60, overlaps=10, sample="s", overwrite="yes")
    assert "removing the stale lock" in proc.stdout
    assert "removing the files of that unfinished preparation" in proc.stdout
    assert not lock.exists() and not (prep / "mu_search.txt").exists()


# ------------------------------------------------------------------ 6. checkpoints

def test_checkpoints_keep_the_last_two(tmp_path):
    """ckpt_keep (default 2): the newest two checkpoints of the run stay; 0 keeps all."""
    runs = tmp_path / "runs"
    run_deck("triaxial_undrained", runs, name="two", ea_max=0.004, ckpt_every=200)
    run_deck("triaxial_undrained", runs, name="all", ea_max=0.004, ckpt_every=200, ckpt_keep=0)
    steps_all = sorted(int(p.name.split(".")[1]) for p in (runs / "all").glob("ckpt.*.restart"))
    steps_two = sorted(int(p.name.split(".")[1]) for p in (runs / "two").glob("ckpt.*.restart"))
    assert len(steps_all) >= 4 and steps_all == list(range(200, steps_all[-1] + 1, 200))
    assert steps_two == steps_all[-2:]


# ------------------------------------------------------------------ 5. a killed run, post-processed

def test_killed_run_is_reported_unfinished(tmp_path):
    """A real run killed with SIGKILL mid-test: no summary.json; tropdem-post report marks it
    UNFINISHED and gives no final or peak numbers."""
    runs = tmp_path / "runs"
    run_deck("prepare", runs)
    proc = subprocess.Popen(deck_cmd("triaxial_undrained", runs, name="hard", ea_max=0.02),
                            cwd=tmp_path, env=engine_env(ENV), stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    thermo = runs / "hard" / "thermo.txt"
    t0 = time.time()
    while not (thermo.exists() and len(thermo.read_text().splitlines()) > 20):
        assert proc.poll() is None and time.time() - t0 < 300
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (runs / "hard" / "summary.json").exists()
    post = subprocess.run([str(BIN / "tropdem-post"), "report", str(runs / "hard"),
                           "--no-progress"], capture_output=True, text=True)
    if post.returncode != 0:          # killed mid-line: the one-line error names the line
        assert "thermo.txt: (line" in post.stderr and post.stderr.count("\n") == 1, post.stderr
        return
    readme = (runs / "hard" / "README.md").read_text()
    assert "**UNFINISHED**" in readme and "final p', q" not in readme and "peak q" not in readme
