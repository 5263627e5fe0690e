"""At equilibrium the wall stresses of fix tropdem/cell equal the contact (Love-Weber) stress.

Love-Weber over the particles in the cell, all their contacts (docs/model.md §8, with the boundary
contacts included): V sigma = sum_p sum_c f^c (x) (x^c - x_p). The ball-ball part is the pair
virial, sum over pairs of (x_i - x_j) (x) f_ij, which `compute pressure NULL pair` reports
divided by the LAMMPS box volume (so it is multiplied back by `vol`). The ball-wall part is
computed here from the dumped positions and radii only, with the law of docs/model.md §7:
f = pi E_mod R (R - d) along the wall normal, lever d = distance of the centre from the wall
plane. V is the volume enclosed by the wall planes. In static equilibrium the two sides are
equal (divergence theorem); 2 % leaves room for the servo's residual motion. The ball-wall term
is O(d50/L) of the total (~15 % here), so the check fails if it is left out.
"""
import numpy as np
import pytest

from tests.helpers.cellsample import VEC, compacted_sample, last_atoms, restart_script, wall_virial
from tests.helpers.lmprun import run_lmp, thermo_table

TARGET = {"sxx": 100e3, "syy": 100e3, "szz": 150e3}


@pytest.fixture(scope="module")
def equilibrium(tmp_path_factory):
    """Anisotropic state held until it is quasi-static; pair and wall virials at the end."""
    d = tmp_path_factory.mktemp("love_weber")
    cols = " ".join(f"f_cell[{k}]" for k in range(1, 13))
    body = f"""fix_modify cell xy stress 100e3 z stress 150e3 virial yes
compute pp all pressure NULL pair
compute pf all pressure NULL fix
thermo 1000
thermo_style custom step ke vol c_pp[1] c_pp[2] c_pp[3] c_pf[1] c_pf[2] c_pf[3] {cols}
thermo_modify format float %.17g
run 30000
dump d all custom 1 atoms.dump id x y z radius
dump_modify d format float %.17g
run 0
"""
    run_lmp(restart_script(compacted_sample(tmp_path_factory), body), d)
    t = {k: v[-1] for k, v in thermo_table(d / "log.lammps").items()}
    return t, last_atoms(d / "atoms.dump")


def test_wall_stress_equals_love_weber_stress(equilibrium):
    t, atoms = equilibrium
    lo = [t[f"f_cell[{VEC[w]}]"] for w in ("xlo", "ylo", "zlo")]
    hi = [t[f"f_cell[{VEC[w]}]"] for w in ("xhi", "yhi", "zhi")]
    V = np.prod(np.array(hi) - np.array(lo))
    w_pair = np.array([t[f"c_pp[{k}]"] for k in (1, 2, 3)]) * t["Volume"]
    w_wall = wall_virial(atoms, lo, hi)
    love_weber = (w_pair + w_wall) / V
    for k, name in enumerate(("sxx", "syy", "szz")):
        wall = t[f"f_cell[{VEC[name]}]"]
        assert wall == pytest.approx(TARGET[name], rel=0.01)       # at the servo's target
        assert love_weber[k] == pytest.approx(wall, rel=0.02), name
        # the boundary term matters: the pair virial alone is off by more than the tolerance
        assert abs(w_pair[k] / V / wall - 1) > 0.05


def test_fix_virial_is_the_wall_contact_term(equilibrium):
    """With 'fix_modify virial yes' compute pressure's fix part is the wall term above."""
    t, atoms = equilibrium
    lo = [t[f"f_cell[{VEC[w]}]"] for w in ("xlo", "ylo", "zlo")]
    hi = [t[f"f_cell[{VEC[w]}]"] for w in ("xhi", "yhi", "zhi")]
    w_wall = wall_virial(atoms, lo, hi)
    w_fix = np.array([t[f"c_pf[{k}]"] for k in (1, 2, 3)]) * t["Volume"]
    assert np.allclose(w_fix, w_wall, rtol=1e-9)
