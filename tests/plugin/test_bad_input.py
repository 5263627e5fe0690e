"""Bad input: each case must stop LAMMPS with a non-zero exit and an ERROR
line that names the offending keyword or value -- never a segfault, a hang or a silent run.

Each case changes one thing in an otherwise valid input (two touching spheres, Table 2
parameters, `run 0`); the expected words are those of the mistake made (the keyword, the
value given, the command), so a generic or misplaced message fails the test.
"""
from __future__ import annotations

import subprocess

import pytest

from tests.helpers.lmprun import error_line, run_lmp

BASE = dict(
    atom_style="sphere",
    atom_map="atom_modify map array",
    comm="comm_modify vel yes",
    atoms="set group all diameter 0.01 density 2710",
    pair_style="pair_style granular/tropdem phase registry",
    pair_coeff="pair_coeff * *",
    neighbor="neighbor 1e-3 bin",
    fix="fix integ all nve/sphere",
    before="",
    after="",
)


def script(**change):
    p = dict(BASE, **change)
    return f"""
units si
atom_style {p['atom_style']}
{p['atom_map']}
boundary f f f
{p['comm']}
region box block -0.1 0.1 -0.1 0.1 -0.1 0.1
create_box 1 box
create_atoms 1 single -0.00499 0 0 units box
create_atoms 1 single 0.00499 0 0 units box
create_atoms 1 single 0.0 0.05 0 units box
{p['atoms']}
{p['pair_style']}
{p['pair_coeff']}
{p['neighbor']}
{p['fix']}
timestep 1e-6
{p['before']}
run 0
{p['after']}
print "REACHED THE END"
"""


def assert_clean_error(proc, words):
    out = proc.stdout
    assert proc.returncode > 0, f"exit code {proc.returncode} (negative = killed by a signal)\n{out[-2000:]}"
    assert "REACHED THE END" not in out
    for bad in ("Segmentation fault", "signal", "Backtrace", "BAD TERMINATION"):
        assert bad not in out, f"{bad!r} in output:\n{out[-2000:]}"
    line = error_line(proc)
    assert line.startswith("ERROR"), f"no ERROR line:\n{out[-2000:]}"
    for w in words:
        assert w in line, f"{w!r} not in {line!r}"
    return line


def run_bad(tmp_path, nprocs=1, files=None, **change):
    for name, text in (files or {}).items():
        (tmp_path / name).write_text(text)
    try:
        return run_lmp(script(**change), tmp_path, nprocs=nprocs, check=False, timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("LAMMPS hung on bad input (no exit within 60 s)")


def test_valid_base_input_runs(tmp_path):
    """The unmodified input runs to the end: each failure below is due to its one change."""
    proc = run_lmp(script(), tmp_path, check=False, timeout=60)
    assert proc.returncode == 0 and "REACHED THE END" in proc.stdout, proc.stdout[-2000:]
    assert error_line(proc) == ""


CASES = {
    # --- the atom style and the communication the pair style needs
    "atom_style atomic": (dict(atom_style="atomic", atoms="mass 1 1.0", fix="fix integ all nve"),
                          ["granular/tropdem", "atom_style sphere"]),
    "comm_modify vel missing": (dict(comm=""), ["granular/tropdem", "comm_modify vel yes"]),
    "no atom map": (dict(atom_map=""), ["granular/tropdem", "atom_modify map"]),
    # --- pair_style settings
    "phase bogus": (dict(pair_style="pair_style granular/tropdem phase bogus"),
                    ["pair_style granular/tropdem", "phase bogus"]),
    "phase without value": (dict(pair_style="pair_style granular/tropdem phase"),
                            ["pair_style granular/tropdem", "missing value", "phase"]),
    "pair_style unknown keyword": (dict(pair_style="pair_style granular/tropdem rule coarse"),
                                   ["pair_style granular/tropdem", "unknown keyword", "rule"]),
    # --- pair_coeff keywords and values
    "missing value": (dict(pair_coeff="pair_coeff * * coarse emod"),
                      ["missing value", "coarse emod"]),
    "missing value mid-line": (dict(pair_coeff="pair_coeff * * coarse mu fine mu 0.3"),
                               ["fine", "mu"]),
    "negative value": (dict(pair_coeff="pair_coeff * * coarse mu -0.1"),
                       ["coarse mu", "-0.1", ">= 0"]),
    "mu < 0 (fine)": (dict(pair_coeff="pair_coeff * * fine mu -0.4"), ["fine mu", "-0.4"]),
    "mur < 0": (dict(pair_coeff="pair_coeff * * coarse mur -0.7"), ["coarse mur", "-0.7"]),
    "D0 < 0": (dict(pair_coeff="pair_coeff * * fine d0 -1e-4"), ["fine d0", "-1e-4"]),
    "F0 < 0": (dict(pair_coeff="pair_coeff * * fine f0 -1.5"), ["fine f0", "-1.5"]),
    "emod = 0": (dict(pair_coeff="pair_coeff * * coarse emod 0"), ["coarse emod", "> 0"]),
    "kratio < 0": (dict(pair_coeff="pair_coeff * * fine kratio -1"), ["fine kratio", "-1"]),
    "non-numeric": (dict(pair_coeff="pair_coeff * * fine f0 abc"),
                    ["abc", "fine f0", "not a number"]),
    "non-numeric emod": (dict(pair_coeff="pair_coeff * * coarse emod 3e8x"), ["3e8x", "coarse emod"]),
    "unknown keyword": (dict(pair_coeff="pair_coeff * * coarse foo 1"), ["unknown keyword", "foo"]),
    "keyword before a block": (dict(pair_coeff="pair_coeff * * mu 0.3"),
                               ["mu", "coarse", "fine"]),
    "fine-only f0 in the coarse block": (dict(pair_coeff="pair_coeff * * coarse f0 1.0"),
                                         ["f0", "fine"]),
    "fine-only d0 in the coarse block": (dict(pair_coeff="pair_coeff * * coarse mu 0.4 d0 1e-3"),
                                         ["d0", "fine"]),
    "f0 without d0": (dict(pair_coeff="pair_coeff * * fine d0 0"), ["f0", "d0"]),
    "damping ratio >= 1": (dict(pair_coeff="pair_coeff * * coarse betan 1.0"), ["betan"]),
    # --- neighbour skin must exceed the range beyond contact D0 (0.5 mm by default)
    "skin < D0": (dict(neighbor="neighbor 4e-4 bin"), ["skin", "0.0004", "D0", "0.0005"]),
    "skin < a larger D0": (dict(pair_coeff="pair_coeff * * fine d0 2e-3"),
                           ["skin", "0.001", "D0", "0.002"]),
    # --- contact_registry
    "freeze without record": (dict(after="contact_registry freeze"),
                              ["contact_registry freeze", "recording"]),
    "freeze margin < 0": (dict(before="contact_registry record", after="contact_registry freeze margin -1e-4"),
                          ["margin", "-1e-4", ">= 0"]),
    "freeze margin not a number": (dict(before="contact_registry record",
                                        after="contact_registry freeze margin big"),
                                   ["margin", "big"]),
    "freeze unknown keyword": (dict(before="contact_registry record",
                                    after="contact_registry freeze gap 1e-4"),
                               ["contact_registry freeze", "gap"]),
    "unknown action": (dict(after="contact_registry forget"), ["contact_registry", "forget"]),
    "record with an argument": (dict(after="contact_registry record now"), ["record"]),
    "read append typo": (dict(after="contact_registry read reg.txt apend"), ["read", "append"]),
    "read missing file": (dict(after="contact_registry read nosuchfile.txt"),
                          ["contact_registry read", "nosuchfile.txt"]),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bad_input(tmp_path, case):
    change, words = CASES[case]
    (tmp_path / "reg.txt").write_text("1 2\n")
    assert_clean_error(run_bad(tmp_path, **change), words)


# --- registry files: the 3 atoms have IDs 1, 2, 3 (atom 2 deleted in the ID-gap case)

REGFILES = {
    "unknown atom ID": ("# registry\n1 2\n1 99\n", "", ["contact_registry read", "99"]),
    "atom ID 0": ("1 2\n0 3\n", "", ["contact_registry read", "line 2", "0"]),
    "deleted atom ID (gap in IDs)": ("1 3\n1 2\n", "group two id 2\ndelete_atoms group two compress no",
                                     ["contact_registry read", "atom ID 2", "does not exist"]),
    "self pair": ("1 2\n3 3\n", "", ["contact_registry read", "line 2", "3 3"]),
    "malformed line (three fields)": ("1 2\n2 3 1\n", "", ["contact_registry read", "line 2",
                                                           "two atom IDs"]),
    "malformed line (not an integer)": ("# ok\n1 2\n\n1 x\n", "", ["contact_registry read",
                                                                   "line 4", "1 x"]),
    "malformed line (float ID)": ("1 2.5\n", "", ["contact_registry read", "line 1", "2.5"]),
}


@pytest.mark.parametrize("nprocs", [1, pytest.param(2, marks=pytest.mark.slow)])
@pytest.mark.parametrize("case", list(REGFILES))
def test_bad_registry_file(tmp_path, case, nprocs):
    text, before, words = REGFILES[case]
    proc = run_bad(tmp_path, nprocs=nprocs, files={"reg.txt": text}, before=before,
                   after="contact_registry read reg.txt")
    assert_clean_error(proc, words)


@pytest.mark.slow
@pytest.mark.parametrize("case", ["skin < D0", "freeze without record", "freeze margin < 0",
                                  "non-numeric"])
def test_bad_input_on_2_ranks_does_not_hang(tmp_path, case):
    change, words = CASES[case]
    assert_clean_error(run_bad(tmp_path, nprocs=2, **change), words)


def test_freeze_margin_not_below_skin(tmp_path):
    proc = run_bad(tmp_path, before="contact_registry record",
                   after="contact_registry freeze margin 1e-3")
    assert_clean_error(proc, ["margin", "0.001", "skin"])


def test_registry_command_without_the_pair_style(tmp_path):
    proc = run_bad(tmp_path, pair_style="pair_style zero 0.02", pair_coeff="pair_coeff * *",
                   before="contact_registry record")
    assert_clean_error(proc, ["contact_registry", "granular/tropdem"])


def test_phases_compute_without_the_pair_style(tmp_path):
    proc = run_bad(tmp_path, pair_style="pair_style zero 0.02", pair_coeff="pair_coeff * *",
                   before="compute ph all contact/phases\nthermo_style custom step c_ph[1]")
    assert_clean_error(proc, ["contact/phases", "granular/tropdem"])
