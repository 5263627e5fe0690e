"""LAMMPS inputs of the benchmark cases: one packing, four contact models, same neighbours.

Models (``MODELS``):
- ``tropdem``  pair granular/tropdem, phase coarse, kinematics granular: every contact follows
  the coarse law of Table 2 (E_mod 370 MPa, K_n/K_s 1, μ 0.4, μ_r 0.7, no dashpots);
- ``granular`` LAMMPS pair granular with the same physics: per type pair (= per size class)
  ``hooke K_n 0`` with K_n of Eq. 2 for the two class radii, ``tangential linear_history K_n 0
  0.4`` (K_s = K_n), ``rolling sds K_n 0 0.7`` (k_roll = K_s), zero damping -- the coarse law
  exactly (tests/plugin/test_vs_pair_granular.py checks the trajectories agree);
- ``hooke``    LAMMPS gran/hooke/history (no rolling resistance, one K_n for all pairs: that of
  two 4 mm spheres, K_t = K_n, μ 0.4, no damping): the cheapest history baseline;
- ``mixture``  pair granular/tropdem, phase registry: a random 30 % of the touching pairs of
  the packing registered coarse, every other contact fine (E_mod 30 MPa, μ_r 0.37,
  F0 = 1.5 N, D0 = 0.5 mm: attraction range active).

Every case: periodic cube, ``neighbor SKIN multi|bin``, ``neigh_modify every 1 delay 0 check
yes``, ``newton on`` (LAMMPS default), nve/sphere with Cundall damping 0.7 (as the decks,
docs/model.md §3), Δt = 1e-6 s, default atom sorting. A
warm-up run, then the timed run (its timing breakdown is the measurement).
"""
from __future__ import annotations

import math

from packing import NCLASS, class_diameters

SKIN = 1.0e-3        # m; > D0 = 0.5 mm (the mixture needs it), same for every model
DT = 1e-6
EMOD, MU, MUR = 370e6, 0.4, 0.7
FINE = "fine emod 30e6 kratio 1 mu 0.4 mur 0.37 f0 1.5 d0 0.5e-3"
MODELS = ("tropdem", "granular", "hooke", "mixture")


def kn(di: float, dj: float, emod: float = EMOD) -> float:
    """Eq. 2: K_n = E_mod π r² / (R_i + R_j), r = min(R_i, R_j)."""
    ri, rj = 0.5 * float(di), 0.5 * float(dj)
    r = min(ri, rj)
    return float(emod * math.pi * r * r / (ri + rj))


def pair_lines(model: str, registry: str | None = None) -> str:
    d = class_diameters()
    if model == "tropdem":
        return ("pair_style granular/tropdem phase coarse kinematics granular\n"
                f"pair_coeff * * coarse emod {EMOD} kratio 1 mu {MU} mur {MUR}\n")
    if model == "mixture":
        assert registry, "the mixture needs a registry file"
        return ("pair_style granular/tropdem phase registry\n"
                f"pair_coeff * * coarse emod {EMOD} kratio 1 mu {MU} mur {MUR} {FINE}\n"
                f"contact_registry read {registry}\n")
    if model == "granular":
        out = ["pair_style granular"]
        for i in range(NCLASS):
            for j in range(i, NCLASS):
                k = repr(kn(d[i], d[j]))
                out.append(f"pair_coeff {i + 1} {j + 1} hooke {k} 0 tangential linear_history "
                           f"{k} 0 {MU} rolling sds {k} 0 {MUR}")
        return "\n".join(out) + "\n"
    if model == "hooke":
        k = repr(kn(d[0], d[0]))
        return f"pair_style gran/hooke/history {k} {k} 0 0 {MU} 0\npair_coeff * *\n"
    raise ValueError(model)


def script(model: str, data: str, steps: int, warmup: int = 200, neigh: str = "multi",
           replicate: tuple[int, int, int] | None = None, registry: str | None = None,
           skin: float = SKIN, extra: str = "") -> str:
    comm = "comm_modify mode multi vel yes" if neigh == "multi" else "comm_modify mode single vel yes"
    rep = f"replicate {replicate[0]} {replicate[1]} {replicate[2]}\n" if replicate else ""
    if data.endswith(".restart"):
        # settled state (states.py): pair style, coefficients, histories and registry inside
        load = f"neighbor {skin!r} {neigh}\n{comm}\nread_restart {data}\nneighbor {skin!r} {neigh}\n{comm}\n"
        # pair granular loses its cutoffs in read_restart (master list cutoff 0, no ghosts):
        # give its coefficients again (the style is the same, so its history fix and the
        # histories read from the restart file stay)
        pair = pair_lines(model) if model == "granular" else ""
    else:
        load = f"""units si
atom_style sphere
atom_modify map array
boundary p p p
neighbor {skin!r} {neigh}
{comm}
read_data {data}
"""
        pair = pair_lines(model, registry)
    return f"""# tropdem benchmark: {model}, neighbor {neigh}
{load}{rep}{pair}
neigh_modify every 1 delay 0 check yes
timestep {DT}
fix integ all nve/sphere
fix damp all damping/cundall 0.7 0.7
{extra}
thermo_style custom step atoms press
thermo {max(steps, warmup)}
run {warmup}
timer full
run {steps}
"""
