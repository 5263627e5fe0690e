"""The one LAMMPS log reader (tropdem_post.lammps_log) on logs written by hand in LAMMPS'
format: finished runs, a killed run, a cut last line, timer full, several instances."""
from tropdem_post.lammps_log import parse_log

FINISHED = """LAMMPS (22 Jul 2025 - Update 4)
Per MPI rank memory allocation (min/avg/max) = 12.5 | 12.6 | 12.68 Mbytes
   Step          Time           v_p
         0   0              1.5
       100   0.001          2.5
Loop time of 0.432 on 2 procs for 100 steps with 400 atoms

98.7% CPU use with 2 MPI tasks x 1 OpenMP threads

MPI task timing breakdown:
Section |  min time  |  avg time  |  max time  |%varavg| %total
---------------------------------------------------------------
Pair    | 0.2        | 0.25       | 0.3        |   0.0 | 57.87
Neigh   | 0.01       | 0.011      | 0.012      |   0.0 |  2.55
Comm    | 0.05       | 0.06       | 0.07       |   0.0 | 13.89
Output  | 0.001      | 0.001      | 0.001      |   0.0 |  0.23
Modify  | 0.1        | 0.1        | 0.1        |   0.0 | 23.15
Other   |            | 0.01       |            |       |  2.31

Nlocal:            200 ave         210 max         190 min
Total # of neighbors = 1234
Neighbor list builds = 7
Dangerous builds = 0
Per MPI rank memory allocation (min/avg/max) = 13 | 13 | 14.5 Mbytes
   Step          Time           v_p
       100   0.001          2.5
       150   0.0015         3.0
Loop time of 0.2 on 2 procs for 50 steps with 400 atoms

50.0% CPU use with 2 MPI tasks x 1 OpenMP threads
Section |  min time  |  avg time  |  max time  |%varavg| %CPU | %total
-----------------------------------------------------------------------
Pair    | 0.1        | 0.12       | 0.14       |   0.0 | 80.0 | 60.0
Total wall time: 0:01:05
"""

KILLED = """LAMMPS (22 Jul 2025 - Update 4)
   Step          Time           v_p
         0   0              1.5
       100   0.001          2.5
       200   0.00"""


def test_finished_runs_rows_and_statistics():
    log = parse_log(FINISHED)
    assert len(log.runs) == 2 and all(r.finished for r in log.runs)
    first, second = log.runs
    assert first.columns == ["Step", "Time", "v_p"] and first.rows == [[0, 0, 1.5], [100, 0.001, 2.5]]
    assert (first.loop, first.procs, first.steps, first.atoms) == (0.432, 2, 100, 400)
    assert first.cpu_pct == 98.7 and first.builds == 7 and first.neighbors == 1234
    assert first.memory_mb == 12.68 and second.memory_mb == 14.5
    pair = first.timings["Pair"]
    assert (pair.min, pair.avg, pair.max, pair.cpu) == (0.2, 0.25, 0.3, None)
    other = first.timings["Other"]
    assert other.min == other.avg == other.max == 0.01
    # timer full: the column after %varavg is the section's %CPU
    assert second.timings["Pair"].cpu == 0.12 * 0.8
    assert log.wall == 65.0 and log.errors == []


def test_killed_run_keeps_its_rows_and_drops_the_cut_line():
    log = parse_log(KILLED + "\nERROR: something (src/x.cpp:1)\n")
    (run,) = log.runs
    assert not run.finished and run.loop is None
    assert run.rows == [[0, 0, 1.5], [100, 0.001, 2.5]]
    assert log.wall is None and log.errors == ["ERROR: something (src/x.cpp:1)"]


def test_wall_times_of_several_instances_add_up():
    text = "Total wall time: 0:00:07\nLAMMPS (x)\nTotal wall time: 1:02:03\n"
    assert parse_log(text).wall == 7 + 3600 + 120 + 3


def test_thermo_reader_and_bench_use_it(tmp_path):
    """tropdem-post's thermo reader and the benchmarks' run parser read the same runs."""
    import sys
    from pathlib import Path
    from tropdem_post.thermo import read_thermo
    p = tmp_path / "log.lammps"
    p.write_text(FINISHED)
    df = read_thermo(p)
    assert list(df["step"]) == [0, 100, 150] and list(df["p"]) == [1.5, 2.5, 3.0]
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    try:
        import lmp
    finally:
        sys.path.pop(0)
    runs = lmp.parse_runs(FINISHED)
    assert [r["steps"] for r in runs] == [100, 50] and runs[0]["Pair_max"] == 0.3
    assert runs[1]["Pair_cpu"] == 0.12 * 0.8 and runs[0]["lmp_mem_mb"] == 12.68
