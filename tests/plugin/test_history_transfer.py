"""A contact's history passing to the partner atom keeps the physics.

Two spheres; sphere 1 spins about y in place, sphere 2 is held; mu = 0 so the only moment is
the rolling moment, which grows as K_r omega t (Eqs. 5-8) until the cap. Between two runs an
atom sort swaps the atoms' local indices, so the contact is stored from the other atom's side
in the second run (newton off: the half list keeps a pair in the row of its lower index).
The moment must continue its linear growth. (LAMMPS' pair granular with rolling sds negates
its rolling displacement in this transfer although that quantity is even under i<->j; its
torque flips sign here — tropdem stores the moment on the first atom, which is odd, and
negates it.)
"""
import math

import numpy as np
import pytest

from tests.helpers.lmprun import read_atom_dump, run_lmp
from tests.helpers.twospheres import EMOD_C, kn, rm

RI, RJ, DELTA, PERIOD, DT = 2e-3, 5e-3, 1e-4, 0.2, 1e-6

SCRIPT = f"""
newton ${{newton}}
units si
atom_style sphere
atom_modify map array sort 0 0
comm_modify vel yes
boundary f f f
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box
# tag 1 at +x, tag 2 at the origin: an atom sort puts tag 2 first
create_atoms 1 single {RI + RJ - DELTA!r} 0 0
create_atoms 1 single 0 0 0
set atom 1 diameter {2 * RI!r} density 2710
set atom 2 diameter {2 * RJ!r} density 2710
group roll id 1
group still id 2
pair_style granular/tropdem phase coarse
pair_coeff * * coarse emod {EMOD_C} mu 0 mur 0.7
neighbor 1e-3 bin
neigh_modify every 1 delay 0 check no
fix spin roll move rotate {RI + RJ - DELTA!r} 0 0 0 1 0 {PERIOD}
fix hold still move linear 0 0 0
timestep {DT}
compute tq all property/atom tqx tqy tqz
dump d all custom 100 atoms.dump id c_tq[1] c_tq[2] c_tq[3]
dump_modify d format float %.17g sort id
run 500
${{sort}}
run 500
"""


@pytest.mark.parametrize("newton", ["on", "off"])
@pytest.mark.parametrize("sort", ["", "atom_modify sort 1 1e-3"])
def test_rolling_moment_continues_through_transfer(tmp_path, newton, sort):
    run_lmp(SCRIPT.replace("${newton}", newton).replace("${sort}", sort), tmp_path)
    omega = 2 * math.pi / PERIOD
    kr = kn(EMOD_C, RI, RJ) * rm(RI, RJ) ** 2
    cap = 0.7 * kn(EMOD_C, RI, RJ) * DELTA * rm(RI, RJ)
    frames = read_atom_dump(tmp_path / "atoms.dump")
    for step, f in frames[1:]:
        expect = min(kr * omega * DT * step, cap)
        # moment on the held sphere (tag 2) along +y: the spinning one drags it along
        assert f["c_tq[2]"][1] == pytest.approx(expect, rel=1e-9), step
        assert f["c_tq[2]"][0] == pytest.approx(-expect, rel=1e-9), step
    assert kr * omega * DT * 1000 < cap    # the test stays on the elastic branch
