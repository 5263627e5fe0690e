"""The fine law acts out to gap D0 although LAMMPS size lists only hold r < R_i + R_j + skin."""
import numpy as np
import pytest

from tests.helpers.lmprun import read_atom_dump
from tests.helpers.twospheres import D0, F0, run_two

RI, RJ = 4e-3, 2.5e-3


def test_pair_at_0p9_d0_after_a_rebuild(tmp_path):
    """Two still spheres at gap 0.9 D0; lists rebuilt every step: the attraction is there at
    every step, F0 (1 - 0.9)."""
    gap = 0.9 * D0
    motion = "fix m1 s1 move linear 0 0 0\nfix m2 s2 move linear 0 0 0"
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ + gap, motion=motion, nsteps=20,
                   phase="fine", extra="neigh_modify every 1 delay 0 check no")
    assert len(rows) == 21
    for _, c in rows:
        assert c["fa"] == pytest.approx(F0 * 0.1, rel=1e-9)
        assert c["fx"] == pytest.approx(F0 * 0.1, rel=1e-9)


def test_pair_closing_in_between_rebuilds_is_not_missed(tmp_path):
    """Both spheres approach at v each: the gap closes by 2 v dt per step. Starting at
    1.1 skin, LAMMPS' own half-skin rule would rebuild only after each moved skin/2, when the
    gap is 0.1 skin < D0 (= 0.5 skin): the attraction would be missing meanwhile. The contact
    memory forces the rebuild in time: at every step the force on the atoms (computed from the
    pair style's own list, unlike compute pair/local which builds a list of its own) is
    F_a = F0 (1 - g/D0) whenever g < D0."""
    skin, v, dt = 2 * D0, 0.5, 1e-6
    gap0 = 1.1 * skin
    nsteps = int((gap0 - 0.2 * D0) / (2 * v * dt))
    motion = f"fix m1 s1 move linear {v} 0 0\nfix m2 s2 move linear {-v} 0 0"
    rows = run_two(tmp_path, ri=RI, rj=RJ, xj=RI + RJ + gap0, motion=motion, nsteps=nsteps,
                   phase="fine", skin=skin, dt=dt)
    atoms = {step: f for step, f in read_atom_dump(tmp_path / "atoms.dump")}
    checked = 0
    for step, c in rows:
        gap = gap0 - 2 * v * dt * step
        if gap < D0:
            assert c["gap"] == pytest.approx(gap, rel=1e-6, abs=1e-12)
            expect = F0 * (1 - gap / D0)
            assert atoms[step]["fx"][0] == pytest.approx(expect, rel=1e-6, abs=1e-9), step
            assert atoms[step]["fx"][1] == pytest.approx(-expect, rel=1e-6, abs=1e-9), step
            checked += 1
    assert checked > 100
