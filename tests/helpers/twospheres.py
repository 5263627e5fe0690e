"""Two-sphere LAMMPS set-ups for the contact-law tests (prescribed motions with fix move)."""
from __future__ import annotations

import math
from pathlib import Path

from .layouts import CONTACT_VALUES
from .lmprun import read_local_dump, run_lmp

EMOD_C, MU_C, MUR_C = 370e6, 0.4, 0.7
EMOD_F, MU_F, MUR_F, F0, D0 = 30e6, 0.4, 0.37, 1.5, 0.5e-3
RHO = 2710.0

# single() extra values, in order (pair_styles/src/contact_columns.h)
COLUMNS = list(CONTACT_VALUES)


def kn(emod: float, ri: float, rj: float) -> float:
    """Eq. 2 of the seed paper."""
    r = min(ri, rj)
    return emod * math.pi * r * r / (ri + rj)


def rm(ri: float, rj: float) -> float:
    """Eq. 6: effective rolling radius."""
    return ri * rj / (ri + rj)


def script(ri: float, rj: float, xj: float, motion: str, nsteps: int, phase: str = "coarse",
           coeff: str = "", dt: float = 1e-6, every: int = 1, extra: str = "",
           skin: float = 1e-3) -> str:
    """Sphere 1 (radius ri) at the origin, sphere 2 (radius rj) at (xj, 0, 0); `motion` holds
    fix commands for groups s1 / s2; contact values dumped every `every` steps to pair.dump."""
    p = " ".join(f"p{k + 1}" for k in range(len(COLUMNS)))
    return f"""
units si
atom_style sphere
atom_modify map array
comm_modify vel yes
boundary f f f
region box block -0.05 0.05 -0.05 0.05 -0.05 0.05
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single {xj!r} 0 0
set atom 1 diameter {2 * ri!r} density {RHO}
set atom 2 diameter {2 * rj!r} density {RHO}
group s1 id 1
group s2 id 2
pair_style granular/tropdem phase {phase}
pair_coeff * * {coeff}
neighbor {skin} bin
neigh_modify every 1 delay 0 check yes
{motion}
compute pl all pair/local dist {p}
compute tq all property/atom tqx tqy tqz
dump dl all local {every} pair.dump c_pl[*]
dump da all custom {every} atoms.dump id x y z fx fy fz c_tq[1] c_tq[2] c_tq[3]
dump_modify da format float %.17g sort id
dump_modify dl format float %.17g
timestep {dt!r}
{extra}
run {nsteps}
"""


def contact_rows(path: Path) -> list[tuple[int, dict[str, float]]]:
    """One dict per frame with the pair's single() values (empty dict: pair not listed)."""
    out = []
    for step, cols in read_local_dump(path):
        row = {}
        if len(cols.get("c_pl[1]", [])):
            row["dist"] = float(cols["c_pl[1]"][0])
            for k, name in enumerate(COLUMNS):
                row[name] = float(cols[f"c_pl[{k + 2}]"][0])
        out.append((step, row))
    return out


def run_two(tmp_path: Path, **kw) -> list[tuple[int, dict[str, float]]]:
    run_lmp(script(**kw), tmp_path)
    return contact_rows(tmp_path / "pair.dump")
