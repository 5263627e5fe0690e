"""A small sample in the loading cell (fix tropdem/cell), shared by the tests/plugin/test_cell_*.py.

One packing of 300 spheres, radii uniform in 2-5 mm, coarse contacts (Table 2), compacted
isotropically to 100 kPa between the six walls, written as a restart file once per pytest
session (a module-level cache: every test module asks the same function).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .lmprun import read_atom_dump, run_lmp, thermo_table
from .packings import DENSITY, random_polydisperse

N_BALLS = 300
RMIN, RMAX = 2e-3, 5e-3
P0 = 100e3               # Pa, compaction stress
DT = 1e-6                # s
EMOD_WALL = 370e6        # Pa, default ball-wall E_mod (K_n = pi E R)

# fix tropdem/cell vector, 1-based as in doc/fix_tropdem_cell.md
VEC = {"xlo": 1, "xhi": 2, "ylo": 3, "yhi": 4, "zlo": 5, "zhi": 6, "sxx": 7, "syy": 8, "szz": 9,
       "ea": 10, "ev": 11, "vol": 12, "e": 13, "p": 14, "q": 15, "I": 16, "ex": 17, "ey": 18,
       "dLx": 19, "dLy": 20, "dLz": 21, "Fxlo": 22, "Fxhi": 23, "Fylo": 24, "Fyhi": 25,
       "Fzlo": 26, "Fzhi": 27, "nc": 28}

PREAMBLE = """units si
atom_style sphere
atom_modify map array
boundary {boundary}
comm_modify vel yes
"""

RUN_SETTINGS = f"""neighbor 1e-3 bin
neigh_modify every 1 delay 0 check yes
comm_modify vel yes
timestep {DT}
"""


def thermo_line(keys, extra: str = "", every: int = 100) -> str:
    """thermo output of the cell vector entries `keys` (names of VEC) at full precision."""
    cols = " ".join(f"f_cell[{VEC[k]}]" for k in keys)
    return (f"thermo {every}\nthermo_style custom step ke {extra} {cols}\n"
            "thermo_modify format float %.17g norm no\n")


def cell(log: Path, key: str) -> np.ndarray:
    """Column `key` of the cell vector in the last run of a log."""
    return thermo_table(log)[f"f_cell[{VEC[key]}]"]


_cache: dict[str, Path] = {}


def compacted_sample(factory) -> Path:
    """Restart file of the sample compacted to P0 (built once per session).

    `factory` is pytest's tmp_path_factory."""
    if "restart" in _cache:
        return _cache["restart"]
    d = factory.mktemp("cell_sample")
    random_polydisperse(d / "loose.data", n=N_BALLS, rmin=RMIN, rmax=RMAX, solid_fraction=0.3,
                        vscale=0.0, seed=3)
    script = PREAMBLE.format(boundary="m m m") + f"""read_data loose.data
pair_style granular/tropdem phase coarse
pair_coeff * *
{RUN_SETTINGS}
fix cell all tropdem/cell box auto xyz stress {P0} vmax 0.5
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
{thermo_line(["sxx", "syy", "szz", "e"], every=2000)}
run 40000
write_restart sample.restart
"""
    run_lmp(script, d, name="in.prep")
    _cache["restart"] = d / "sample.restart"
    _cache["data"] = d / "loose.data"
    return _cache["restart"]


def loose_data(factory) -> Path:
    """Data file of the loose packing the sample is compacted from (box 0..L, spheres may
    stick out of it)."""
    compacted_sample(factory)
    return _cache["data"]


def sample_radii(factory) -> np.ndarray:
    """Radii of the sample's spheres (from its data file)."""
    compacted_sample(factory)
    atoms = _cache["data"].read_text().split("Atoms # sphere")[1].split("Velocities")[0]
    rows = [ln.split() for ln in atoms.splitlines() if ln.strip()]
    assert len(rows) == N_BALLS
    return np.array([0.5 * float(r[2]) for r in rows])


def restart_script(restart: Path, body: str) -> str:
    """Continue from a restart file with the cell fix restored (no plugin load: lmp auto-loads)."""
    return f"""read_restart {restart}
{RUN_SETTINGS}
fix cell all tropdem/cell
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
{body}
"""


def wall_virial(atoms: dict[str, np.ndarray], lo, hi, emod: float = EMOD_WALL) -> np.ndarray:
    """Diagonal of sum over ball-wall contacts of (x - x_c) f, from positions and radii only:
    K_n = pi E R, f = K_n (R - d), lever d = distance of the centre from the wall plane."""
    X = np.stack([atoms["x"], atoms["y"], atoms["z"]], axis=1)
    R = atoms["radius"]
    W = np.zeros(3)
    for k in range(3):
        for d in (X[:, k] - lo[k], hi[k] - X[:, k]):
            m = d < R
            W[k] += np.sum(d[m] * math.pi * emod * R[m] * (R[m] - d[m]))
    return W


def last_atoms(path: Path) -> dict[str, np.ndarray]:
    return read_atom_dump(path)[-1][1]


SOLID_DENSITY = DENSITY
