#!/usr/bin/env python3
"""Closed-form benchmark of the two loading cells: Thornton's (1979) face-centred cubic array of
equal spheres under axisymmetric compression along [001] at constant lateral stress.

Closed form (derivation in bench/THORNTON.md): of the 12 contacts of a sphere, 8 are inclined at
45 degrees to the axis and 4 lie in the lateral plane. With N, T the normal and tangential forces
of an inclined contact and N' the normal force of a lateral one, the Love-Weber stress gives
sigma_1 / sigma_3 = 2 (N + T) / (N - T + N'); at the peak the inclined contacts slide (T = mu N)
and the lateral ones have opened (N' = 0):

    (sigma_1 / sigma_3)_peak = 2 (1 + mu) / (1 - mu)

Cells: `periodic` (box deformed by fix deform/pressure with remap x; stresses from the virial)
and `walls` (fix tropdem/cell, six frictionless rigid walls, stresses from the wall forces).
An n x n x n array of cubic cells: the periodic cell holds 4 n^3 spheres, the wall cell the
(n+1)-plane array with its faces, 4 n^3 + 6 n^2 + 3 n + 1 spheres.

    .venv/bin/python bench/thornton_fcc.py            # writes the table of bench/THORNTON.md
    .venv/bin/python bench/thornton_fcc.py --sizes 2 4 --mu 0.25
"""
from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from tropdem_plugin.launch import lammps_command
from tropdem_post.lammps_log import parse_log

HERE = Path(__file__).resolve().parent
LMP = Path(sys.executable).parent / "lmp"

D = 10e-3            # m, sphere diameter
RHO = 2650.0         # kg/m^3
EMOD = 370e6         # Pa, coarse E_mod (Table 2); walls: the fix's default, the same E_mod
SIGMA3 = 100e3       # Pa, lateral stress
RATE = 0.1           # 1/s, axial strain rate (compression): I = 1.6e-4
EA_MAX = 2e-3        # axial strain of the test (the peak is at ~1e-3)
DTFACTOR = 0.2


def closed_form(mu: float) -> float:
    return 2.0 * (1.0 + mu) / (1.0 - mu)


def timestep() -> float:
    m = RHO * math.pi * D ** 3 / 6.0
    kn = EMOD * math.pi * (D / 2) ** 2 / D
    return DTFACTOR * math.sqrt(m / kn)


def overlap_for(sigma: float) -> float:
    """Initial overlap of the periodic array at isotropic stress `sigma` (Love-Weber: per sphere
    12 contacts at distance d, each shared by two spheres: p = 2 N d / V_s, V_s = a^3 / 4 the
    volume per sphere, a = sqrt(2) d the cubic cell)."""
    kn = EMOD * math.pi * (D / 2) ** 2 / D
    d = D
    vs = (math.sqrt(2.0) * d) ** 3 / 4.0
    return sigma * vs / (2.0 * d) / kn


def wall_rate(n: int) -> float:
    """Axial strain rate of the wall cell: RATE at n = 2, then with a constant wall speed
    (RATE * 2 / n): at a fixed strain rate the walls of a larger array move faster and the
    peak overshoots dynamically (n = 8, mu = 0.25: +0.1 % at 0.1/s, -1.2 % at 0.02/s)."""
    return RATE * 2.0 / max(n, 2)


def script(cell: str, n: int, mu: float, ea_max: float = EA_MAX, rate: float | None = None) -> str:
    if rate is None:
        rate = RATE if cell == "periodic" else wall_rate(n)
    dt = timestep()
    nsteps = int(math.ceil(ea_max / (rate * dt)))
    every = max(1, nsteps // 400)
    head = f"""units si
atom_style sphere
atom_modify map array
comm_modify vel yes
"""
    common = f"""set group all diameter {D!r} density {RHO!r}
pair_style granular/tropdem phase coarse
pair_coeff * * coarse emod {EMOD!r} mu {mu!r} mur 0
neighbor {0.05 * D!r} bin
neigh_modify every 1 delay 0 check yes
timestep {dt!r}
fix nve all nve/sphere
fix damp all damping/cundall 0.7 0.7
"""
    if cell == "periodic":
        a = math.sqrt(2.0) * (D - overlap_for(SIGMA3))
        return head + f"""boundary p p p
lattice fcc {a!r}
region box block 0 {n} 0 {n} 0 {n}
create_box 1 box
create_atoms 1 box
{common}
compute pv all pressure NULL virial
variable s1 equal c_pv[3]
variable s3 equal 0.5*(c_pv[1]+c_pv[2])
variable ea equal (v_lz0-lz)/v_lz0
variable lz0 equal {n * a!r}
fix def all deform/pressure 1 z erate {-rate!r} x pressure {SIGMA3!r} 20 y pressure {SIGMA3!r} 20 &
    normalize/pressure yes max/rate {10 * rate!r} remap x
fix_modify def press pv
thermo {every}
thermo_style custom step v_ea v_s1 v_s3
thermo_modify format float %.10g
run {nsteps}
"""
    if cell == "walls":
        a = math.sqrt(2.0) * D
        return head + f"""boundary m m m
lattice fcc {a!r}
region atoms block -0.01 {n + 0.01} -0.01 {n + 0.01} -0.01 {n + 0.01}
region box block -1 {n + 1} -1 {n + 1} -1 {n + 1}
create_box 1 box
create_atoms 1 region atoms
{common}
fix cell all tropdem/cell box auto xyz stress {SIGMA3!r} vmax 0.05
thermo 1000
run 20000
fix_modify cell reference xy stress {SIGMA3!r} z strain rate {rate!r}
variable s1 equal f_cell[9]
variable s3 equal 0.5*(f_cell[7]+f_cell[8])
variable ea equal f_cell[10]
thermo {every}
thermo_style custom step v_ea v_s1 v_s3
thermo_modify format float %.10g
run {nsteps}
"""
    raise ValueError(f"cell {cell!r}: expected periodic or walls")


def natoms(cell: str, n: int) -> int:
    return 4 * n ** 3 if cell == "periodic" else 4 * n ** 3 + 6 * n ** 2 + 3 * n + 1


def parse_last_run(log: str) -> dict[str, list[float]]:
    """The thermo columns of a log's last run (tropdem_post.lammps_log, the one log reader)."""
    t = parse_log(log).thermo_blocks()[-1]
    return {c: t[c].tolist() for c in t.columns}


def result(cell: str, n: int, mu: float, log: str) -> dict:
    """Peak sigma1/sigma3 of a case's LAMMPS log (its last run), the axial strain at the peak,
    the number of spheres and the closed form."""
    t = parse_last_run(log)
    ratios = [s1 / s3 for s1, s3 in zip(t["v_s1"], t["v_s3"]) if s3 > 0]
    k = max(range(len(ratios)), key=ratios.__getitem__)
    return {"cell": cell, "n": n, "mu": mu, "spheres": natoms(cell, n), "peak": ratios[k],
            "ea_peak": t["v_ea"][k], "closed_form": closed_form(mu),
            "s3_end": t["v_s3"][-1]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[2, 4, 6, 8, 10])
    ap.add_argument("--mu", type=float, nargs="+", default=[0.25, 0.5])
    ap.add_argument("--cells", nargs="+", default=["periodic", "walls"])
    args = ap.parse_args(argv)
    print("| cell | n | spheres | mu | closed form | peak sigma1/sigma3 | error | eps_a at peak |")
    print("|---|---|---|---|---|---|---|---|")
    for mu in args.mu:
        for cell in args.cells:
            for n in args.sizes:
                r = run(cell, n, mu)
                err = r["peak"] / r["closed_form"] - 1.0
                print(f"| {cell} | {n} | {r['spheres']} | {mu:g} | {r['closed_form']:.4f} | "
                      f"{r['peak']:.4f} | {100 * err:+.2f} % | {r['ea_peak']:.2e} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
