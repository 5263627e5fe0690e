"""Settled starting states of the benchmark runs (restart files under bench/_packings/).

A data file keeps positions but no contact history: a frictional packing read from it loses
the shear springs and rolling moments that held it, and collapses (from rest, spheres reach
~10 m/s within 50 steps and the lists are rebuilt every ~50 steps). That is not what a
quasi-static deck looks like. So every model starts from its own settled state: the packing
is read, run with the model for ``SETTLE_STEPS`` steps with Cundall and mass-proportional
viscous damping, brought to rest and written with ``write_restart`` -- contact histories
included (the tropdem contact memory and registry, pair granular's and gran/hooke/history's
history fixes all go into restart files). The timed runs read it back.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

from cases import pair_lines
from lmp import run_lammps
from packing import DENSITY, NCLASS, PACK_DIR, class_diameters, make_packing, registry_file

SETTLE_STEPS = 3000
TAU = 1e-3    # s, relaxation time of the viscous damping


def _viscous() -> str:
    d = class_diameters()
    m0 = float(DENSITY * math.pi / 6.0 * d[0] ** 3)
    scale = " ".join(f"scale {k + 1} {float(d[k] / d[0]) ** 3!r}" for k in range(1, NCLASS))
    return f"fix visc all viscous {m0 / TAU!r} {scale}"


SETTLE = """
units si
atom_style sphere
atom_modify map array
boundary p p p
neighbor 1.0e-3 multi
comm_modify mode multi vel yes
read_data {data}
{pair}
neigh_modify every 1 delay 0 check yes
timestep 1e-6
fix integ all nve/sphere
fix damp all damping/cundall 0.7 0.7
{viscous}
compute ke all ke
thermo_style custom step press c_ke
thermo {every}
run {steps}
unfix damp
unfix visc
velocity all set 0 0 0
set group all omega 0 0 0
write_restart {out}
"""

REPLICATE = """
units si
atom_style sphere
atom_modify map array
boundary p p p
read_data {data}
replicate {rep}
write_data {out} nocoeff
"""


def replicated_packing(n: int, rep: tuple[int, int, int]) -> Path:
    """The packing of n spheres replicated rep times (weak scaling), as a data file."""
    base = make_packing(n)
    if rep == (1, 1, 1):
        return base
    tag = "x".join(map(str, rep))
    out = base.with_name(base.stem + f"_rep{tag}.data")
    if not out.exists():
        res = run_lammps(REPLICATE.format(data=base.name, rep=" ".join(map(str, rep)),
                                          out=out.name + ".tmp"),
                         PACK_DIR, name=f"in.rep_{n}_{tag}")
        Path(str(out) + ".tmp").rename(out)
    return out


def settled_state(model: str, data: Path, log=print) -> Path:
    """Restart file of `model` settled on the packing `data` (cached)."""
    out = data.with_name(f"{data.stem}.{model}.restart")
    if out.exists():
        return out
    reg = None
    if model == "mixture":
        reg, nreg, npairs = registry_file(data)
        log(f"registry: {nreg} pairs of {data.name} registered coarse (of {npairs} candidates)")
        reg = reg.name
    log(f"settling {model} on {data.name} ({SETTLE_STEPS} damped steps) ...")
    script = SETTLE.format(data=data.name, pair=pair_lines(model, reg), viscous=_viscous(),
                           every=SETTLE_STEPS // 6, steps=SETTLE_STEPS, out=out.name + ".tmp")
    res = run_lammps(script, PACK_DIR, name=f"in.settle_{data.stem}_{model}")
    (PACK_DIR / f"log.settle_{data.stem}_{model}").write_text(res.output)
    Path(str(out) + ".tmp").rename(out)
    return out
