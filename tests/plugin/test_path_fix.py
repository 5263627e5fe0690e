"""fix tropdem/path in LAMMPS: the legs' ends and reversals, the rate rule against its closed
form at the printed p' and eps_a, the start ramp, the end that stops the run, both cells, the
state across a restart, and bad input refused with an ERROR naming the keyword."""
import numpy as np
import pytest

from tests.helpers.lmprun import error_line, run_lmp

SETUP = """units si
atom_style sphere
atom_modify map array
boundary {boundary}
tropdem_packing packing.data n 200 ratio 4 overlaps 20 types 4 seed 5
read_data packing.data
pair_style granular/tropdem phase registry
pair_coeff * * coarse emod 370e6 kratio 1 mu 0.4 mur 0.7 &
               fine emod 30e6 kratio 1 mu 0.4 mur 0.37 f0 1.5 d0 0.5e-3
neighbor 1.0e-3 multi
comm_modify mode multi vel yes
timestep 1e-6
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
"""
WALLS = SETUP.format(boundary="m m m") + """fix cell all tropdem/cell box auto xyz stress 100e3 vmax 0.5
run 2000
"""
RULE = "inertial 0.02 d50 4e-3 rho 2710 p0 100e3"
ROW = ("fix rows all print 1 \"$(step) $(f_cell[10]:%.17g) $(f_cell[14]:%.17g) $(f_path[1]) "
       "$(f_path[4]:%.17g) $(f_path[7]:%.17g) $(f_cell[9]:%.17g) $(time:%.17g)\" file rows.txt "
       "screen no\n")


def rows(path):
    return np.loadtxt(path, ndmin=2)


def floor_rate():
    return 0.1 * 0.02 / (4e-3 * np.sqrt(2710 / 100e3))


def closed_form_rate(p, ea):
    """The engineering rate of I = 0.02 at p' (true rate rate/(1 - ea)), at least the floor."""
    return np.maximum(0.02 * np.sqrt(np.maximum(p, 0) / 2710) / 4e-3 * (1 - ea), floor_rate())


def test_wall_cell_loop_reversals_rate_and_end(tmp_path):
    """Drained, a loop at 0.2 % of depth 0.05 %, on to 0.5 %: the legs change on the first step
    past each end, the rate of every step is the rule's at that step's p' and eps_a (no ramp),
    the run stops when the path ends (far below its step limit)."""
    script = WALLS + f"""fix path all tropdem/path cell cell {RULE} lateral stress 100e3 &
    loop 0.002 0.0005 strain 0.005
{ROW}run 100000 upto
print "END $(step) $(f_path[3]) $(f_path[1]) $(f_path[2])"
"""
    proc = run_lmp(script, tmp_path)
    end = next(ln.split() for ln in proc.stdout.splitlines() if ln.startswith("END"))
    assert end[2] == "1" and end[3] == "3" and end[4] == "3", end
    assert int(end[1]) < 50000
    r = rows(tmp_path / "rows.txt")
    step, ea, p, leg, rate = r[:, 0], r[:, 1], r[:, 2], r[:, 3], r[:, 4]
    # the leg of each row and its ends: leg 0 until ea >= 0.002, 1 until ea <= 0.0015, 2 to 0.005
    change = np.flatnonzero(np.diff(leg)) + 1
    assert list(leg[change]) == [1, 2, 3]
    assert ea[change[0]] >= 0.002 and ea[change[0] - 1] < 0.002
    assert ea[change[1]] <= 0.0015 and ea[change[1] - 1] > 0.0015
    assert ea[change[2]] >= 0.005 and ea[change[2] - 1] < 0.005
    assert step[-1] == step[change[2]]           # the run stopped on the step the path ended
    # the rate set at each step is the rule at that step's p' and eps_a, in the leg's direction
    sign = np.where(leg == 1, -1.0, 1.0)
    live = leg < 3
    want = sign * closed_form_rate(p, ea)
    assert np.allclose(rate[live], want[live], rtol=1e-12, atol=0)
    # the walls follow it: the strain of the next step moved by rate dt (relative to L0)
    d = np.diff(ea)[live[:-1]]
    assert np.allclose(d, (rate[:-1] * 1e-6)[live[:-1]], rtol=2e-6, atol=1e-13)


def test_ramp_raises_each_legs_rate_from_zero(tmp_path):
    """ramp R: the rate of leg k, n steps after its start step, is the rule's times
    (1 - cos(pi n/T))/2 for n < T (T = f_path[8], R transit times L sqrt(rho/E) in steps)."""
    script = WALLS + f"""fix path all tropdem/path cell cell {RULE} ramp 4 emod 370e6 &
    lateral stress 100e3 strain 0.002 strain 0.001
{ROW}variable zext equal bound(all,zmax)-bound(all,zmin)
print "EXTENT $(v_zext:%.17g)"
run 100000 upto
print "RAMP $(f_path[8])"
"""
    proc = run_lmp(script, tmp_path)
    T = float(next(ln.split()[1] for ln in proc.stdout.splitlines() if ln.startswith("RAMP")))
    assert T > 10
    r = rows(tmp_path / "rows.txt")
    step, ea, p, leg, rate = r[:, 0], r[:, 1], r[:, 2], r[:, 3], r[:, 4]
    start = {0: 2000.0}
    k = np.flatnonzero(np.diff(leg)) + 1
    start[1] = step[k[0]]
    for j in (0, 1):
        sel = (leg == j) & (step < step[-1])
        n = step[sel] + 1 - start[j]               # the walls move at the next step
        s = np.where(n < T, 0.5 * (1 - np.cos(np.pi * n / T)), 1.0)
        want = (1 if j == 0 else -1) * closed_form_rate(p[sel], ea[sel]) * s
        assert np.allclose(rate[sel], want, rtol=1e-12, atol=1e-300), j
        assert (n < T).sum() > 5


def test_oedometer_load_unload_hold(tmp_path):
    """Lateral walls fixed: compression until p' >= 150 kPa, extension until sigma_v <= 110
    kPa, then sigma_v held at 110 kPa for half the loading time (servo), then the run stops."""
    script = WALLS + f"""fix path all tropdem/path cell cell {RULE} lateral fixed &
    load p 150e3 unload sv 110e3 hold 110e3 fraction 0.5
{ROW}run 200000 upto
print "END $(f_path[3]) $(f_cell[1]:%.17g) $(f_cell[2]:%.17g)"
"""
    proc = run_lmp(script, tmp_path)
    end = next(ln.split() for ln in proc.stdout.splitlines() if ln.startswith("END"))
    assert end[1] == "1"
    r = rows(tmp_path / "rows.txt")
    step, ea, p, leg, sv, t = r[:, 0], r[:, 1], r[:, 2], r[:, 3], r[:, 6], r[:, 7]
    k = np.flatnonzero(np.diff(leg)) + 1
    assert len(k) == 3
    assert p[k[0]] >= 150e3 and p[k[0] - 1] < 150e3
    assert sv[k[1]] <= 110e3 and sv[k[1] - 1] > 110e3
    t_load = t[k[0]] - t[0]                      # leg 0 started at the set-up (row 0, step 2000)
    assert t[k[2]] - t[k[1]] >= 0.5 * t_load - 1e-12
    assert t[k[2] - 1] - t[k[1]] < 0.5 * t_load
    hold = (leg == 2)
    assert abs(sv[hold][-1] / 110e3 - 1) < 0.05   # the servo holds it


def test_periodic_box_constant_volume_cycles(tmp_path):
    """The periodic box, lateral volume: the box volume stays, L_z follows eps_a from the
    reference length, two cycles of 0.1 % are counted and the run stops at the end."""
    script = SETUP.format(boundary="p p p") + f"""compute pv all pressure NULL virial
compute st all tropdem/stress pv rate 0 d50 4e-3 rho 2710
variable p equal c_st[4]
variable v0 equal $(vol:%.17g)
fix path all tropdem/path box p v_p {RULE} lateral volume cycles 0.001 2
fix rows all print 1 "$(step) $(f_path[5]:%.17g) $(lz:%.17g) $(vol:%.17g) $(f_path[1]) $(f_path[7]:%.17g) $(f_path[11]:%.17g)" file rows.txt screen no
run 100000 upto
print "END $(f_path[3]) $(f_path[7]:%.17g) $(v_v0:%.17g)"
"""
    proc = run_lmp(script, tmp_path)
    end = next(ln.split() for ln in proc.stdout.splitlines() if ln.startswith("END"))
    assert end[1] == "1"
    assert float(end[2]) == pytest.approx(2.0, abs=0.05)
    r = rows(tmp_path / "rows.txt")
    ea, lz, vol, leg, lz0 = r[:, 1], r[:, 2], r[:, 3], r[:, 4], r[:, 6]
    assert np.allclose(vol, float(end[3]), rtol=1e-10)
    assert np.allclose(ea, (lz0 - lz) / lz0, rtol=0, atol=1e-15)
    assert ea.max() == pytest.approx(0.001, abs=5e-5) and ea.min() == pytest.approx(-0.001, abs=5e-5)
    assert leg.max() == 5


@pytest.mark.parametrize("nprocs", [1, 2])
def test_restart_continues_the_leg_and_its_ramp(tmp_path, nprocs):
    """Stopped inside the ramp of the unloading leg, written to a restart file, read back with
    the same fix command: the leg, its start step and the ramp go on; the rows after the
    restart are those of the uninterrupted run (wall cell: to 1e-9 for 50 steps) and the path
    ends at the same step (within 10)."""
    fixcmd = (f"fix path all tropdem/path cell cell {RULE} ramp 4 emod 370e6 lateral stress 100e3 "
              "loop 0.002 0.0005 strain 0.003\n")
    whole = WALLS + fixcmd + ROW + "run 100000 upto\n"
    run_lmp(whole, tmp_path / "whole", nprocs=nprocs)
    a = rows(tmp_path / "whole" / "rows.txt")
    k = np.flatnonzero(np.diff(a[:, 3]))[0] + 1      # the unloading leg starts at this row
    stop = int(a[k, 0]) + 10
    first = WALLS + fixcmd + ROW + f"run {stop} upto\nwrite_restart cut.restart\n"
    run_lmp(first, tmp_path / "cut", nprocs=nprocs)
    again = ("read_restart cut.restart\nneighbor 1.0e-3 multi\ncomm_modify mode multi vel yes\n"
             "fix nve all nve/sphere\nfix damp all damping/cundall 0.7 0.7\n"
             "fix cell all tropdem/cell\n" + fixcmd + ROW.replace("rows.txt", "rows2.txt") +
             "run 100000 upto\n")
    run_lmp(again, tmp_path / "cut", nprocs=nprocs)
    # (the first row is the set-up's of the resumed run, at the restart step)
    b = rows(tmp_path / "cut" / "rows2.txt")
    assert b[0, 0] == stop and b[0, 3] == 1
    b = b[1:]
    n = min(50, len(b))
    ia = np.searchsorted(a[:, 0], b[:n, 0])
    for col in (1, 2, 4):
        assert np.allclose(b[:n, col], a[ia, col], rtol=1e-9, atol=1e-15), col
    assert abs(b[-1, 0] - a[-1, 0]) <= 10


def test_restart_with_another_path_is_refused(tmp_path):
    script = WALLS + f"""fix path all tropdem/path cell cell {RULE} lateral stress 100e3 strain 0.002
run 10
write_restart a.restart
clear
read_restart a.restart
fix cell all tropdem/cell
fix path all tropdem/path cell cell {RULE} lateral stress 100e3 strain 0.003
run 1
"""
    proc = run_lmp(script, tmp_path, check=False)
    assert proc.returncode != 0 and "another path" in error_line(proc)


@pytest.mark.parametrize("args, words", [
    (f"cell cell {RULE} strain 0.01", "missing 'lateral"),
    (f"cell cell inertial 0.02 d50 4e-3 rho 2710 lateral volume strain 0.01", "missing 'p0'"),
    (f"cell cell {RULE} lateral volume", "no legs"),
    (f"cell cell {RULE} lateral volume strain abc", "'strain' is not a number"),
    (f"cell cell {RULE} lateral volume loop 0.01 0", "loop depth"),
    (f"cell cell {RULE} lateral volume cycles 0.01 1.5", "whole number"),
    (f"cell cell {RULE} lateral volume ramp 2 strain 0.01", "needs 'emod"),
    (f"cell cell {RULE} lateral sideways strain 0.01", "lateral sideways"),
    (f"cell cell {RULE} lateral volume load q 1e6", "'load q'"),
    (f"cell cell {RULE} lateral volume strain 0.01 speed 2", "unknown keyword 'speed'"),
    (f"cell nothere {RULE} lateral volume strain 0.01", "cell nothere: no fix"),
    (f"cell damp {RULE} lateral volume strain 0.01", "not tropdem/cell"),
    (f"{RULE} lateral volume strain 0.01", "missing 'cell ID'"),
])
def test_bad_input_names_the_keyword(tmp_path, args, words):
    script = WALLS.replace("run 2000\n", "") + f"fix path all tropdem/path {args}\nrun 1\n"
    proc = run_lmp(script, tmp_path, check=False)
    assert proc.returncode != 0
    assert words in error_line(proc), proc.stdout[-1500:]


def test_box_needs_p_and_periodic_only_legs(tmp_path):
    base = SETUP.format(boundary="p p p")
    for args, words in [(f"box {RULE} lateral volume strain 0.01", "needs 'p v_name'"),
                        (f"box p v_x {RULE} lateral fixed strain 0.01", "'lateral fixed' needs"),
                        (f"box p v_x {RULE} lateral volume hold 1e5 1", "'hold' needs"),
                        (f"box p v_x {RULE} lateral stress 1e5 strain 0.01", "needs 'press ID'")]:
        proc = run_lmp(base + f"variable x equal 1\nfix path all tropdem/path {args}\nrun 1\n",
                       tmp_path, check=False)
        assert proc.returncode != 0 and words in error_line(proc), (args, proc.stdout[-800:])
