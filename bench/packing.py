"""Reproducible benchmark packings: paper grading, solid fraction 0.63, periodic cube.

Grading (docs/model.md §1, Table 2: D_min = 4 mm, D_max/D_min = 10): ``NCLASS`` diameters
log-spaced from 4 to 40 mm, equal solid mass in every class -- the discrete form of a grading
curve that is a straight line of % finer by mass against log D, i.e. number density
∝ D⁻³ per unit log D. Every class is one atom type with one diameter, so that LAMMPS'
``pair granular``, whose ``hooke`` stiffness is set per *type pair*, can be given exactly the
Eq. 2 stiffness K_n = E π r² / (R_i + R_j) of every pair: the "same physics" comparison is
exact, not approximate.

Two stages, in one LAMMPS run:
1. a loose, non-overlapping random cloud at solid fraction ``PHI_LOOSE``: the plugin's
   ``tropdem_packing`` with ``classes NCLASS`` (the discrete log-uniform grading above, type =
   class; random sequential addition, largest spheres first; fixed seed), a LAMMPS data file;
2. LAMMPS compresses the periodic box isotropically (``fix deform``, COMPRESS_STEPS) to
   φ = 0.63 with the coarse law (compaction friction ``MU_COMPACT``, ``MUR_COMPACT``, Cundall
   damping), relaxes it at constant volume (Table 2 friction, RELAX_STEPS, Cundall plus a
   mass-proportional viscous damping that also stops the rattlers), brings it to rest and
   writes it with ``write_data`` under ``bench/_packings/`` (cached).

With friction 0.4 / rolling 0.7 the packing is jammed at 0.63 (≈ 0.4–0.5 MPa, 1.5–1.6 touching
contacts per sphere, many small spheres rattling); with μ = 0.1 it was not (it relaxed to ~10 Pa).
Building them takes, on the 2-core machine, ~1.5 min (N = 5100), ~4 min (20 000) and ~30 min
(80 000); the benchmark then reuses them.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lmp import run_lammps

DMIN, DMAX = 4e-3, 40e-3     # m
NCLASS = 8                   # size classes = atom types
DENSITY = 2710.0             # kg/m3 (G_s = 2.71, docs/model.md §1)
PHI_LOOSE = 0.30             # solid fraction of the random cloud
PHI = 0.63                   # target solid fraction
MU_COMPACT = 0.4             # friction during compaction (docs/model.md §7: controls the void ratio)
MUR_COMPACT = 0.7            # rolling friction during compaction
DT = 1e-6                    # s
COMPRESS_STEPS = 30000
RELAX_STEPS = 30000
TAU = 1e-3                   # s, relaxation time of the viscous damping of the relaxation
SEED = 20230501
PACK_DIR = Path(__file__).resolve().parent / "_packings"


def class_diameters(nclass: int = NCLASS) -> np.ndarray:
    return DMIN * (DMAX / DMIN) ** (np.arange(nclass) / (nclass - 1))


def type_diameters(path: Path) -> dict[int, set[float]]:
    """The diameters of each atom type in a packing data file."""
    lines = Path(path).read_text().splitlines()
    n = int(next(ln.split()[0] for ln in lines if ln.strip().endswith("atoms")))
    k = next(i for i, ln in enumerate(lines) if ln.startswith("Atoms"))
    out: dict[int, set[float]] = {}
    for ln in lines[k + 2:k + 2 + n]:
        w = ln.split()
        out.setdefault(int(w[1]), set()).add(float(w[2]))
    return out


COMPRESS = """
units si
atom_style sphere
atom_modify map array
boundary p p p
neighbor 1.0e-3 multi
comm_modify mode multi vel yes
tropdem_packing {loose} n {n} grading loguniform dmin {dmin!r} ratio {ratio!r} classes {nclass} &
  fraction {phi_loose} density {density} seed {seed}
# the edge of the cube at solid fraction {phi}
variable L equal (v_tropdem_vs/{phi})^(1.0/3.0)
read_data {loose}
pair_style granular/tropdem phase coarse
pair_coeff * * coarse mu {mu} mur {mur}
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix integ all nve/sphere
fix damp all damping/cundall 0.7 0.7
compute ph all contact/phases
compute ke all ke
compute rke all erotate/sphere
thermo_style custom step atoms vol press c_ph[1] c_ke c_rke
thermo 5000
fix shrink all deform 1 x final 0 $(v_L:%.17g) y final 0 $(v_L:%.17g) z final 0 $(v_L:%.17g) remap x
run {compress}
unfix shrink
pair_coeff * * coarse mu 0.4 mur 0.7
# mass-proportional viscous damping (relaxation time TAU) also stops the rattlers, which
# the Cundall damping (proportional to the force) does not slow down
fix visc all viscous {gamma} {scale}
run {relax}
velocity all set 0 0 0
set group all omega 0 0 0
write_data {out} nocoeff
"""


def packing_path(n: int, seed: int = SEED) -> Path:
    return PACK_DIR / f"pack_N{n}_s{seed}.data"


def make_packing(n: int, seed: int = SEED, nprocs: int = 1, log=print) -> Path:
    """The compressed packing of n spheres (cached under bench/_packings/)."""
    out = packing_path(n, seed)
    if out.exists():
        return out
    PACK_DIR.mkdir(parents=True, exist_ok=True)
    log(f"packing N={n}: random cloud at phi={PHI_LOOSE} (tropdem_packing), compressed to "
        f"phi={PHI} in LAMMPS ...")
    loose = PACK_DIR / f"loose_N{n}_s{seed}.data"
    tmp = out.with_suffix(".tmp")
    d = class_diameters()
    m0 = float(DENSITY * math.pi / 6.0 * d[0] ** 3)
    scale = " ".join(f"scale {k + 1} {float(d[k] / d[0]) ** 3!r}" for k in range(1, NCLASS))
    script = COMPRESS.format(loose=loose.name, n=n, dmin=DMIN, ratio=DMAX / DMIN, nclass=NCLASS,
                             phi_loose=PHI_LOOSE, density=DENSITY, seed=seed, phi=PHI,
                             mu=MU_COMPACT, mur=MUR_COMPACT, gamma=repr(m0 / TAU), scale=scale,
                             dt=DT, compress=COMPRESS_STEPS, relax=RELAX_STEPS, out=tmp.name)
    res = run_lammps(script, PACK_DIR, nprocs=nprocs, name=f"in.pack_N{n}")
    (PACK_DIR / f"log.pack_N{n}").write_text(res.output)
    # the classes the plugin wrote are those the pair lines of cases.py give stiffnesses for
    got = type_diameters(loose)
    want = {k + 1: {float(dk)} for k, dk in enumerate(d)}
    if got != {k: v for k, v in want.items() if k in got}:
        raise RuntimeError(f"{loose}: the diameters of the types {got} are not "
                           f"class_diameters() {want}")
    tmp.rename(out)
    loose.unlink()
    return out


def contact_pairs(path: Path, margin: float = 0.0):
    """Pairs (i < j, atom IDs) of a packing data file with gap < margin (0: touching);
    periodic orthogonal box (not necessarily a cube: replicated packings)."""
    ids, rad, pos, L = read_packing(path)
    n = len(ids)
    rmax = rad.max()
    nc = np.maximum(1, (L / (2 * rmax + margin)).astype(int))    # cells per axis
    h = L / nc
    cell = np.floor(pos / h).astype(int) % nc
    key = (cell[:, 0] * nc[1] + cell[:, 1]) * nc[2] + cell[:, 2]
    from collections import defaultdict
    members = defaultdict(list)
    for m in np.argsort(key):
        members[key[m]].append(m)
    members = {k: np.array(v) for k, v in members.items()}
    pairs = []
    for k, mem in members.items():
        cx, cy, cz = k // (nc[1] * nc[2]), (k // nc[2]) % nc[1], k % nc[2]
        neigh = []
        for a in (-1, 0, 1):
            for b in (-1, 0, 1):
                for c in (-1, 0, 1):
                    kk = (((cx + a) % nc[0]) * nc[1] + (cy + b) % nc[1]) * nc[2] + (cz + c) % nc[2]
                    if kk in members:
                        neigh.append(members[kk])
        neigh = np.unique(np.concatenate(neigh))
        dd = pos[neigh][None, :, :] - pos[mem][:, None, :]
        dd -= L * np.round(dd / L)
        dist = np.sqrt((dd ** 2).sum(-1))
        touch = dist < rad[mem][:, None] + rad[neigh][None, :] + margin
        ii, jj = np.nonzero(touch)
        a, b = ids[mem[ii]], ids[neigh[jj]]
        keep = a < b
        pairs.append(np.column_stack([a[keep], b[keep]]))
    pairs = np.unique(np.concatenate(pairs), axis=0)
    return pairs, n


def read_packing(path: Path):
    """ids, radii, positions (from the box origin), box lengths (3) of a LAMMPS data file."""
    lines = Path(path).read_text().splitlines()
    lo, hi = np.zeros(3), np.zeros(3)
    k = 0
    while not lines[k].startswith("Atoms"):
        for ax, name in enumerate(("xlo xhi", "ylo yhi", "zlo zhi")):
            if lines[k].endswith(name):
                lo[ax], hi[ax] = map(float, lines[k].split()[:2])
        k += 1
    n = int(next(ln.split()[0] for ln in lines if ln.strip().endswith("atoms")))
    rows = np.array([ln.split()[:7] for ln in lines[k + 2:k + 2 + n]], dtype=float)
    ids = rows[:, 0].astype(int)
    return ids, 0.5 * rows[:, 2], rows[:, 4:7] - lo, hi - lo


def registry_file(path: Path, fraction: float = 1.0, margin: float = 0.0,
                  seed: int = SEED) -> tuple[Path, int, int]:
    """A registry of the packing: a random `fraction` (default all) of the pairs whose gap is
    below `margin` (default 0: the touching pairs, as the paper registers the contacts of the
    relaxed packing, docs/model.md §6), fixed seed. With the defaults the settled benchmark mixture
    has about 30 % coarse contacts (the paper: 29 %, its Fig. 8)."""
    tag = f"reg{int(round(100 * fraction))}" + (f"m{margin * 1e6:.0f}um" if margin else "")
    out = path.with_suffix(f".{tag}.txt")
    pairs, _ = contact_pairs(path, margin)
    rng = np.random.default_rng(seed + 1)
    pick = pairs[rng.random(len(pairs)) < fraction] if fraction < 1.0 else pairs
    if not out.exists():
        with open(out, "w") as fh:
            fh.write(f"# {len(pick)} of {len(pairs)} pairs with gap < {margin} m of {path.name} "
                     f"(seed {seed + 1})\n")
            for a, b in pick:
                fh.write(f"{a} {b}\n")
    return out, len(pick), len(pairs)


if __name__ == "__main__":
    import sys
    for n in map(int, sys.argv[1:] or ["5100"]):
        print(make_packing(n))
