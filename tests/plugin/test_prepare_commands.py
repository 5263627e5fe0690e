"""The preparation's commands in LAMMPS: tropdem_equilibrate (chunks until equilibrium,
pair_styles/doc/tropdem_equilibrate.md) and tropdem_search's trial limit and inactive search
(pair_styles/doc/tropdem_search.md). The rules themselves have GoogleTests
(pair_styles/unittest/test_equilibrium.cpp, test_calibration.cpp); here: that the commands run
them on the variables they name, stop the run where the rule says, and refuse bad input.

The equilibrate cases run one atom in a box; the variables are functions of the step, so the
chunk that reaches equilibrium is known beforehand: the first whose last step satisfies them."""
from __future__ import annotations

import re

import pytest

from tests.helpers.lmprun import error_line, run_lmp

BOX = """units lj
region box block 0 1 0 1 0 1
create_box 1 box
create_atoms 1 single 0.5 0.5 0.5
mass 1 1.0
fix nve all nve
"""


def equilibrate(tmp_path, variables: str, command: str, check: bool = True):
    """runs ``command`` after ``variables``; returns (final step, process)"""
    proc = run_lmp(BOX + variables + command + "\nprint 'final step $(step)'\n", tmp_path,
                   check=check)
    steps = re.findall(r"^final step (\d+)", proc.stdout, re.M)
    return (int(steps[0]) if steps else None), proc


def warnings(proc):
    """the commands' WARNING lines (not LAMMPS' own about the bare box)"""
    return [ln for ln in proc.stdout.splitlines() if ln.startswith("WARNING: tropdem_")]


# ------------------------------------------------------------------ tropdem_equilibrate

def test_stops_after_the_first_chunk_below_the_ufr_tolerance(tmp_path):
    # ufr 1 until step 1500, then 0.01: chunks of 500 end at 500, 1000, 1500 -> stop at 1500
    step, proc = equilibrate(tmp_path, "variable ufr equal ternary(step>=1500,0.01,1)\n",
                             "tropdem_equilibrate every 500 max 10 ufr v_ufr 0.02")
    assert step == 1500 and not warnings(proc)
    assert "equilibrate: step 1500 ufr 0.01" in proc.stdout
    # the thermo output is every chunk: the rows of the sections are 0 500, 500 1000, ...
    assert re.search(r"^\s+1000\s", proc.stdout, re.M) and not re.search(r"^\s+750\s", proc.stdout, re.M)


def test_the_mean_stress_must_be_within_its_tolerance_too(tmp_path):
    # ufr fine from the start; p = 1.2e5 until step 2000, then 1.02e5: within 3 % of 1e5 there
    step, proc = equilibrate(tmp_path, "variable ufr equal 0.001\n"
                             "variable p equal ternary(step>=2000,1.02e5,1.2e5)\n",
                             "tropdem_equilibrate every 500 max 10 ufr v_ufr 0.02 p v_p 1e5 0.03")
    assert step == 2000 and not warnings(proc)
    assert "p 102000 Pa (target 100000)" in proc.stdout


def test_no_contact_left_is_equilibrium(tmp_path):
    # a huge ratio (no contact force to compare with) but no contacts: the first chunk
    step, _ = equilibrate(tmp_path, "variable ufr equal 1e300\nvariable nc equal 0\n",
                          "tropdem_equilibrate every 500 max 10 ufr v_ufr 0.02 contacts v_nc")
    assert step == 500
    step, proc = equilibrate(tmp_path, "variable ufr equal 1e300\nvariable nc equal 3\n",
                             "tropdem_equilibrate every 200 max 3 ufr v_ufr 0.02 contacts v_nc")
    assert step == 600


def test_max_chunks_without_equilibrium_warns_and_goes_on(tmp_path):
    step, proc = equilibrate(tmp_path, "variable ufr equal 0.5\n",
                             "tropdem_equilibrate every 200 max 3 ufr v_ufr 0.02")
    assert step == 600
    w = warnings(proc)
    assert w and "no equilibrium after 3 chunks of 200 steps" in w[0] and "ufr 0.5" in w[0]


def test_the_stress_error_is_compared_at_15_digits(tmp_path):
    # (3.09 - 3)/3 = 0.029999999999999954 in double, 0.03 at 15 digits: not below 0.03, so no
    # chunk is in equilibrium; 3.08 is (0.0267): the first chunk
    step, proc = equilibrate(tmp_path, "variable ufr equal 0\nvariable p equal 3.09\n",
                             "tropdem_equilibrate every 100 max 2 ufr v_ufr 0.02 p v_p 3 0.03")
    assert step == 200 and warnings(proc)
    step, proc = equilibrate(tmp_path, "variable ufr equal 0\nvariable p equal 3.08\n",
                             "tropdem_equilibrate every 100 max 2 ufr v_ufr 0.02 p v_p 3 0.03")
    assert step == 100 and not warnings(proc)


@pytest.mark.parametrize("args, words", [
    ("max 3 ufr v_ufr 0.02", "keyword every is required"),
    ("every 100 ufr v_ufr 0.02", "keyword max is required"),
    ("every 100 max 3", "keyword ufr is required"),
    ("every 0 max 3 ufr v_ufr 0.02", "every 0: must be > 0"),
    ("every 100 max 3 ufr ufr 0.02", "ufr ufr: expected an equal-style variable v_NAME"),
    ("every 100 max 3 ufr v_ufr 0", "ufr tolerance 0: must be > 0"),
    ("every 100 max 3 ufr v_nothing 0.02", "ufr v_nothing: variable nothing does not exist"),
    ("every 100 max 3 ufr v_a 0.02", "ufr v_a: variable a is not equal-style"),
    ("every 100 max 3 ufr v_ufr 0.02 p v_ufr 0 0.03", "p target 0: must be > 0"),
    ("every 100 max 3 ufr v_ufr 0.02 p v_ufr 1e5", "keyword p needs 3 value(s)"),
    ("every 100 max 3 ufr v_ufr 0.02 tol 3", "unknown keyword tol"),
])
def test_bad_input_is_an_error_before_any_run(tmp_path, args, words):
    step, proc = equilibrate(tmp_path, "variable ufr equal 0.01\nvariable a atom x\n",
                             f"tropdem_equilibrate {args}", check=False)
    assert proc.returncode != 0 and words in error_line(proc), proc.stdout[-1500:]
    assert "Setting up Verlet run" not in proc.stdout


# ------------------------------------------------------------------ tropdem_search

def search(tmp_path, lines: str, check: bool = True):
    report = "print 'next ${s_next} status ${s_status} trials ${s_trials}'\n"
    proc = run_lmp("\n".join(ln + "\n" + report for ln in lines.strip().splitlines()), tmp_path,
                   check=check)
    return re.findall(r"^next (\S+) status (\S+) trials (\S+)", proc.stdout, re.M), proc


def test_an_inactive_search_is_its_one_trial_as_given(tmp_path):
    # X0 passed on as written (0.40, not 0.4), outside [min, max]: no search, done at once
    states, proc = search(tmp_path, "tropdem_search s start 0.40 active no target 1 tol 0.1 "
                          "min 1 max 2 slope +1")
    assert states == [("0.40", "done", "0")]
    _, proc = search(tmp_path, "tropdem_search s start 0.40 active no target 1 tol 0.1 min 1 "
                     "max 2 slope +1\ntropdem_search s result 0.40 1", check=False)
    assert "search s has ended (done)" in error_line(proc)


def test_the_trial_limit_keeps_the_last_trial(tmp_path):
    # f = x^2, target 2 within 1e-12 from 1: 1 -> 1, 2 -> 4 (bracketed), then the limit of 2
    states, proc = search(tmp_path, "tropdem_search s start 1 target 2 tol 1e-12 min 0 max 10 "
                          "slope +1 trials 2\ntropdem_search s result 1 1\n"
                          "tropdem_search s result 2 4")
    assert states == [("1", "trial", "0"), ("2", "trial", "1"), ("2", "done", "2")]
    w = warnings(proc)
    assert w and "tropdem_search s: 2 trials without a value within 1e-12 of 2" in w[0]
    assert "keeping trial 2 (value 4)" in w[0]


def test_a_limit_on_a_failed_trial_keeps_the_closest_that_ran(tmp_path):
    # slope -1, target 0.5: 120 -> 0.8 (next: 240), 240 -> 0.6 (closer; next above it), that
    # count cannot be placed: the limit of 3 keeps 240, which the caller runs again
    states, proc = search(tmp_path, "tropdem_search s start 120 target 0.5 tol 0.01 min 1 "
                          "max 400 slope -1 integer yes trials 3\n"
                          "tropdem_search s result 120 0.8\ntropdem_search s result 240 0.6\n"
                          "tropdem_search s fail ${s_next}")
    assert states[1] == ("240", "trial", "1")
    assert int(states[2][0]) > 240 and states[2][1] == "trial"
    assert states[3] == ("240", "done", "3")
    assert "keeping trial 240 (value 0.6)" in warnings(proc)[0]


def test_a_limit_with_no_trial_that_ran_is_an_error(tmp_path):
    _, proc = search(tmp_path, "tropdem_search s start 120 target 0.5 tol 0.01 min 1 max 400 "
                     "slope -1 integer yes trials 1\ntropdem_search s fail 120", check=False)
    assert proc.returncode != 0
    assert "tropdem_search s: none of its 1 trials could be run (the last: 120)" in error_line(proc)


@pytest.mark.parametrize("args, words", [
    ("start 1 target 2 tol 1e-6 min 0 max 10 slope +1 trials 0", "trials 0: must be > 0"),
    ("start 1 target 2 tol 1e-6 min 0 max 10 slope +1 active maybe", "maybe"),
    ("start 11 target 2 tol 1e-6 min 0 max 10 slope +1", "X0 11 outside [min, max]"),
])
def test_bad_start_is_an_error(tmp_path, args, words):
    _, proc = search(tmp_path, f"tropdem_search s {args}", check=False)
    assert proc.returncode != 0 and words in error_line(proc), proc.stdout[-1500:]
