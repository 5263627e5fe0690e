"""Small reproducible sphere packings written as LAMMPS data files (test fixtures)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

DENSITY = 2710.0  # kg/m3 (G_s = 2.71)


def write_data(path: Path, pos: np.ndarray, radius: np.ndarray, types: np.ndarray,
               box: tuple[float, float, float], vel: np.ndarray | None = None,
               omega: np.ndarray | None = None, ntypes: int | None = None) -> Path:
    """LAMMPS data file for atom_style sphere (SI units, box from 0 to box)."""
    n = len(pos)
    ntypes = ntypes or int(types.max())
    lines = [f"tropdem test packing\n\n{n} atoms\n{ntypes} atom types\n"]
    for k, ax in enumerate("xyz"):
        lines.append(f"0 {float(box[k])!r} {ax}lo {ax}hi\n")
    lines.append("\nAtoms # sphere\n\n")
    pos, radius = np.asarray(pos, dtype=float).tolist(), np.asarray(radius, dtype=float).tolist()
    for m in range(n):
        lines.append(f"{m + 1} {int(types[m])} {2 * radius[m]!r} {DENSITY} "
                     f"{pos[m][0]!r} {pos[m][1]!r} {pos[m][2]!r}\n")
    if vel is not None:
        lines.append("\nVelocities\n\n")
        w = (omega if omega is not None else np.zeros_like(vel)).tolist()
        vel = np.asarray(vel, dtype=float).tolist()
        for m in range(n):
            lines.append(f"{m + 1} {vel[m][0]!r} {vel[m][1]!r} {vel[m][2]!r} "
                         f"{w[m][0]!r} {w[m][1]!r} {w[m][2]!r}\n")
    Path(path).write_text("".join(lines))
    return Path(path)


def bidisperse_lattice(path: Path, n1d: int = 6, r_small: float = 2e-3, r_big: float = 3e-3,
                       gap_factor: float = 1.002, jitter: float = 1e-3, vscale: float = 0.1,
                       wscale: float = 30.0, seed: int = 1) -> Path:
    """Alternating small/big spheres on a cubic lattice (spacing gap_factor*(r_s+r_b)), with a
    small random jitter (fraction of the spacing) and random velocities/spins, periodic box.
    Type 1 = small, type 2 = big."""
    rng = np.random.default_rng(seed)
    spacing = (r_small + r_big) * gap_factor
    idx = np.array([(i, j, k) for i in range(n1d) for j in range(n1d) for k in range(n1d)])
    pos = (idx + 0.5) * spacing + rng.normal(0.0, jitter * spacing, idx.shape)
    types = 1 + idx.sum(axis=1) % 2
    radius = np.where(types == 1, r_small, r_big)
    vel = rng.normal(0.0, vscale, idx.shape)
    omega = rng.normal(0.0, wscale, idx.shape)
    L = n1d * spacing
    return write_data(path, pos, radius, types, (L, L, L), vel, omega, ntypes=2)


def random_polydisperse(path: Path, n: int = 400, rmin: float = 2e-3, rmax: float = 5e-3,
                        solid_fraction: float = 0.35, vscale: float = 0.05, seed: int = 2,
                        ntypes: int = 1, sizes: tuple[float, ...] | None = None) -> Path:
    """Non-overlapping random spheres (uniform radii) in a periodic cube, random velocities.
    With ``sizes``: each sphere gets one of these radii at random, atom type k + 1 for
    sizes[k] (a per type pair law then holds exactly)."""
    rng = np.random.default_rng(seed)
    if sizes:
        kind = rng.integers(0, len(sizes), n)
        radius = np.asarray(sizes, dtype=float)[kind]
    else:
        kind = np.zeros(n, dtype=int)
        radius = rng.uniform(rmin, rmax, n)
    L = (np.sum(4.0 / 3.0 * np.pi * radius ** 3) / solid_fraction) ** (1.0 / 3.0)
    pos = np.zeros((n, 3))
    placed = 0
    order = np.argsort(-radius, kind="stable")
    radius, kind = radius[order], kind[order]
    for m in range(n):
        for _ in range(10000):
            p = rng.uniform(0.0, L, 3)
            d = pos[:placed] - p
            d -= L * np.round(d / L)
            if placed == 0 or np.all(np.sqrt((d ** 2).sum(1)) > radius[:placed] + radius[m]):
                pos[placed] = p
                placed += 1
                break
        else:
            raise RuntimeError("could not place sphere; lower solid_fraction")
    vel = rng.normal(0.0, vscale, (n, 3))
    return write_data(path, pos, radius, kind + 1, (L, L, L), vel,
                      ntypes=max(ntypes, int(kind.max()) + 1))
