"""Readers on small hand-written dumps and thermo files (plain, gzip, multi-frame, patterns)."""
import gzip
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

from tropdem_post import read_contacts, read_particles
from tropdem_post.columns import parse_column_map
from tropdem_post.thermo import read_thermo

PARTICLES = """\
ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS pp pp fm
0.0 0.01
0.0 0.02
-0.001 0.03
ITEM: ATOMS id type x y z radius vx
2 1 0.004 0.0 0.0 0.002 0.5
1 2 0.0 0.0 0.0 0.002 -0.5
ITEM: TIMESTEP
1000
ITEM: UNITS
si
ITEM: TIME
0.001
ITEM: NUMBER OF ATOMS
1
ITEM: BOX BOUNDS pp pp fm
0.0 0.01
0.0 0.02
0.0 0.029
ITEM: ATOMS id type x y z radius vx
7 1 0.001 0.002 0.003 0.0015 0.0
"""

CONTACTS_RAW = """\
ITEM: TIMESTEP
500
ITEM: NUMBER OF ENTRIES
3
ITEM: BOX BOUNDS pp pp pp
0 1
0 1
0 1
ITEM: ENTRIES c_ids[1] c_ids[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pl[7] c_pl[8] c_pl[9]
1 2 1 -1e-5 3.0 0 0 3.0 0 0 0.002
1 3 0 5e-3 0 0 0 0 0 0 0
2 3 2 2e-4 0.0 0 -0.4 0 0 -0.0023 0
"""
RAW_ORDER = "id1,id2,phase,gap,fn,fx,fy,fz,dx,dy,dz"


def write(path, text, gz=False):
    with (gzip.open if gz else open)(path, "wt") as fh:
        fh.write(text)
    return path


@pytest.mark.parametrize("gz", [False, True])
def test_particle_dump_two_frames(tmp_path, gz):
    frames = list(read_particles(write(tmp_path / "p.dump", PARTICLES, gz)))
    assert [f.timestep for f in frames] == [0, 1000]
    a, b = frames
    assert a.ids.tolist() == [2, 1] and a.types.tolist() == [1, 2]
    assert np.array_equal(a.x, [[0.004, 0, 0], [0, 0, 0]])
    assert a.radius.tolist() == [0.002, 0.002]
    assert a.extra["vx"].tolist() == [0.5, -0.5]
    assert a.box.periodic == (True, True, False)
    assert a.box.volume == pytest.approx(0.01 * 0.02 * 0.031)
    assert (b.index, b.line) == (1, 12)            # its ITEM: TIMESTEP line
    assert b.ids.tolist() == [7] and b.box.lengths[2] == pytest.approx(0.029)


def test_tilted_box_bounds_are_unwrapped(tmp_path):
    # xy = -0.002, xz = yz = 0: LAMMPS writes the bounding box x range [xlo + xy, xhi]
    bounds = "ITEM: BOX BOUNDS xy xz yz pp pp pp\n-0.002 0.011 -0.002\n0 0.02 0\n0 0.03 0"
    text = PARTICLES.replace("ITEM: BOX BOUNDS pp pp fm\n0.0 0.01\n0.0 0.02\n-0.001 0.03", bounds, 1)
    frame = next(iter(read_particles(write(tmp_path / "t.dump", text))))
    assert frame.box.lo.tolist() == [0.0, 0.0, 0.0]
    assert frame.box.hi.tolist() == [0.011, 0.02, 0.03]
    assert frame.box.tilt.tolist() == [-0.002, 0.0, 0.0]
    assert frame.box.volume == pytest.approx(0.011 * 0.02 * 0.03)


def test_one_file_per_frame_pattern_in_timestep_order(tmp_path):
    first, second = PARTICLES.split("ITEM: TIMESTEP\n1000")
    write(tmp_path / "dump.1000.txt", "ITEM: TIMESTEP\n1000" + second)
    write(tmp_path / "dump.0.txt.gz", first, gz=True)     # gzip told by content, not name
    write(tmp_path / "dump.0.txt", first)
    frames = list(read_particles(tmp_path / "dump.*.txt"))
    assert [f.timestep for f in frames] == [0, 1000]       # 0 before 1000, numerically
    assert [f.index for f in frames] == [0, 0]            # frame number within its file


def test_contact_dump_raw_names_mapped_by_position_and_by_name(tmp_path):
    path = write(tmp_path / "c.dump", CONTACTS_RAW)
    by_pos = next(iter(read_contacts(path, parse_column_map(RAW_ORDER))))
    raw = CONTACTS_RAW.split("ITEM: ENTRIES ")[1].split("\n")[0].split()
    by_name = next(iter(read_contacts(path, dict(zip(raw, RAW_ORDER.split(","))))))
    for c in (by_pos, by_name):
        assert c.timestep == 500 and len(c) == 2           # the phase-0 row is dropped
        assert c.id1.tolist() == [1, 2] and c.id2.tolist() == [2, 3]
        assert c.phase.tolist() == [1, 2]
        assert c.touching.tolist() == [True, False]
        assert np.array_equal(c.force, [[0, 0, 3.0], [0, -0.4, 0]])
        assert np.array_equal(c.branch, [[0, 0, 0.002], [0, -0.0023, 0]])
        assert np.allclose(c.normals, [[0, 0, 1], [0, -1, 0]])


def test_contact_dump_with_named_columns_and_extras(tmp_path):
    text = CONTACTS_RAW.replace(CONTACTS_RAW.split("ITEM: ENTRIES ")[1].split("\n")[0],
                                RAW_ORDER.replace(",", " ") + " slide")
    text = "\n".join(line + (" 1" if line[:1].isdigit() and " " in line else "")
                     for line in text.split("\n"))
    c = next(iter(read_contacts(write(tmp_path / "c.dump.gz", text, gz=True))))
    assert c.extra["slide"].tolist() == [1, 1] and c.fn.tolist() == [3.0, 0.0]


def test_empty_contact_frame(tmp_path):
    text = CONTACTS_RAW.replace("ENTRIES\n3", "ENTRIES\n0").split("1 2 1")[0]
    c = next(iter(read_contacts(write(tmp_path / "c.dump", text), parse_column_map(RAW_ORDER))))
    assert len(c) == 0 and c.force.shape == (0, 3)


LOG = """\
LAMMPS (22 Jul 2025)
units si
Per MPI rank memory allocation (min/avg/max) = 5 | 5 | 5 Mbytes
   Step          Vol          v_ea          v_ev          Pzz
         0   1e-06          0             0             1000
       100   9.9e-07        0.01          0.01          1100
Loop time of 0.5 on 1 procs for 100 steps with 2 atoms

   Step          Vol          v_ea          v_ev          Pzz
       100   9.9e-07        0.01          0.01          1101
       200   9.8e-07        0.02          0.02          1200
Loop time of 0.5 on 1 procs for 100 steps with 2 atoms
Total wall time: 0:00:01
"""


def test_lammps_log_runs_joined(tmp_path):
    df = read_thermo(write(tmp_path / "log.lammps", LOG))
    assert df["step"].tolist() == [0, 100, 200]               # the repeated step 100 once
    assert {"volume", "ea", "ev", "pzz"} <= set(df.columns)   # Vol -> volume, v_ea -> ea
    assert df["pzz"].tolist() == [1000, 1101, 1200]           # the later run's row wins
    assert df["volume"].tolist() == [1e-6, 9.9e-7, 9.8e-7]


@pytest.mark.parametrize("text", [
    "# step,volume,ea,sxx\n0,1e-6,0.0,5\n10,2e-6,0.5,6\n",
    "# Fix print output for fix out\nstep volume ea sxx\n0 1e-6 0.0 5\n10 2e-6 0.5 6\n",
    "Step,V_vol,eps,sxx\n0,1e-6,0.0,5\n10,2e-6,0.5,6\n",
])
def test_thermo_tables(tmp_path, text):
    df = read_thermo(write(tmp_path / "thermo.csv", text), rename={"v_vol": "volume", "eps": "ea"})
    assert df["step"].tolist() == [0, 10]
    assert df["volume"].tolist() == [1e-6, 2e-6] and df["ea"].tolist() == [0.0, 0.5]
    assert df["sxx"].tolist() == [5, 6]
