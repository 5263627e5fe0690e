"""Bad input to fix tropdem/cell stops LAMMPS with an ERROR line that names the keyword."""
import pytest

from tests.helpers.cellsample import PREAMBLE
from tests.helpers.lmprun import error_line, run_lmp

BOX = "box -0.01 0.01 -0.01 0.01 -0.01 0.01"


def deck(fix: str, after: str = "", boundary: str = "f f f", run: str = "run 0") -> str:
    return PREAMBLE.format(boundary=boundary) + f"""region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.004 0.001 0
set type 1 diameter 0.004 density 2710
pair_style granular/tropdem phase coarse
pair_coeff * *
neighbor 1e-3 bin
timestep 1e-6
fix nve all nve/sphere
fix cell all tropdem/cell {fix}
{after}
{run}
"""


CASES = [
    # (fix arguments, commands after, words the ERROR line must contain)
    (f"{BOX} z servo 1e5", "", ["unknown mode 'servo'", "'z'"]),
    ("box -0.01 0.01 0.01 -0.01 -0.01 0.01", "", ["box", "yhi", "ylo", "negative area"]),
    ("box -0.01 0.01 -0.01 0.01 -0.01 -0.01", "", ["box", "zhi", "zlo", "area"]),
    (f"{BOX} z fixed 1e5", "", ["'z fixed' takes no target", "1e5"]),
    (f"{BOX} xy fixed v_s", "", ["'xy fixed' takes no target"]),
    ("box -0.001 0.01 -0.01 0.01 -0.01 0.01", "", ["box", "wall xlo", "crosses 1 particle"]),
    ("box -0.01 0.0045 -0.01 0.01 -0.01 0.01", "", ["box", "wall xhi", "crosses 1 particle"]),
    (f"{BOX} z stress -5", "", ["'z stress'", ">= 0"]),
    (f"{BOX} z stress", "", ["'z stress' expects a target"]),
    (f"{BOX} z strain 0.1", "", ["'z strain' expects 'rate R'", "0.1"]),
    (f"{BOX} z strain rate", "", ["'z strain rate' expects"]),
    (f"{BOX} x volume", "", ["'xy volume'", "'x volume'"]),
    (f"{BOX} xy volume z stress 1e5", "", ["'xy volume'", "z stress"]),
    (f"{BOX} z stress v_nothere", "", ["variable 'nothere'", "'z stress'", "does not exist"]),
    (f"{BOX} z strain v_a", "variable a atom x", ["variable 'a'", "not an equal-style"]),
    (f"{BOX} mu -0.1", "", ["'mu'", ">= 0"]),
    (f"{BOX} alpha 1.5", "", ["'alpha'", "(0, 1]"]),
    (f"{BOX} vmax 0", "", ["'vmax'", "> 0"]),
    (f"{BOX} emod abc", "", ["'abc'", "'emod'", "not a number"]),
    (f"{BOX} wobble 3", "", ["unknown keyword 'wobble'"]),
    (f"{BOX} z strain rate 0.1 0.2", "", ["unexpected value '0.2'"]),
    ("z stress 1e5", "", ["keyword 'box' is required"]),
    (f"{BOX}", "fix_modify cell box auto", ["'box' can only be given when the fix is defined"]),
    (f"{BOX}", "fix_modify cell stiffness 3", ["unknown keyword 'stiffness'"]),
]


@pytest.mark.parametrize("fix,after,words", CASES, ids=[c[0][len(BOX):].strip() or c[0] + "|" + c[1]
                                                        for c in CASES])
def test_bad_input_names_the_keyword(tmp_path, fix, after, words):
    proc = run_lmp(deck(fix, after), tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0 and line, proc.stdout[-2000:]
    assert "tropdem/cell" in line or "fix_modify" in line, line
    for w in words:
        assert w in line, (w, line)


def test_periodic_box_is_refused(tmp_path):
    proc = run_lmp(deck(BOX, boundary="p p f"), tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0 and "non-periodic" in line and "boundary" in line, line


def test_wall_outside_a_fixed_box(tmp_path):
    """boundary f: walls outside the box stop the run (particles would be lost)."""
    proc = run_lmp(deck("box -0.01 0.06 -0.01 0.01 -0.01 0.01"), tmp_path, check=False)
    line = error_line(proc)
    assert "wall xhi" in line and "outside the simulation box" in line and "boundary f" in line
    # a wall that leaves the box during the run (extension at 5000 /s: 0.1 mm per step)
    proc = run_lmp(deck(BOX, after="fix_modify cell x strain rate -5000", run="run 2000"),
                   tmp_path / "run", check=False)
    line = error_line(proc)
    assert "outside the simulation box" in line, line


def test_good_input_runs(tmp_path):
    """The same deck with valid modes runs (so the failures above are the keywords')."""
    proc = run_lmp(deck(f"{BOX} xy stress 1e4 z strain rate 0.1 mu 0.2 kratio 2 alpha 0.5 "
                        "vmax 0.01 emod 3e7 d50 0.004",
                        after="variable s equal 2e4\nfix_modify cell z stress v_s xy volume",
                        run="run 10"), tmp_path, check=False)
    # z stress with xy volume is refused at the run, so switch z to strain first
    assert "'xy volume'" in error_line(proc)
    proc = run_lmp(deck(f"{BOX} xy stress 1e4 z strain rate 0.1 mu 0.2 kratio 2",
                        after="fix_modify cell xy volume z strain rate 1", run="run 10"),
                   tmp_path / "ok")
    assert proc.returncode == 0
