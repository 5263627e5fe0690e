"""Love–Weber stress of a contact set (Pa, compression positive), with the ball–wall contacts
of a loading cell (the particle dump's wall columns)."""
from __future__ import annotations

import numpy as np

from .contacts import ContactFrame
from .labtest import axisymmetric_pq

# columns fix tropdem/cell gives the particle dumps (pcols in decks/common/cell_walls.in):
# wall force on the particle, its wall virial wv_ab = Σ f_a (x − x_c)_b, number of wall contacts
WALL_FORCE = ("wfx", "wfy", "wfz")
WALL_VIRIAL = tuple(f"wv{a}{b}" for a in "xyz" for b in "xyz")
WALL_CONTACTS = "nwall"


def wall_virial(extra: dict[str, np.ndarray]) -> np.ndarray | None:
    """Σ over the particles of their ball–wall contacts' f_a (x − x_c)_b (N m, 3×3, f on the
    particle, x_c the contact point on the wall) from a particle frame's wall columns; None if
    the frame has none (no walls, or a dump written without them)."""
    if not all(c in extra for c in WALL_VIRIAL):
        return None
    return np.array([float(np.sum(extra[c])) for c in WALL_VIRIAL]).reshape(3, 3)


def stress_from_contacts(contacts: ContactFrame, volume: float,
                         boundary: np.ndarray | None = None) -> np.ndarray:
    """σ_ij = (1/V) [Σ_c f_i d_j + B_ij], f = force on particle 1 (N), d = x1 − x2 (m), V in m³,
    B the ball–wall term Σ f_i (x − x_c)_j (:func:`wall_virial`; None: no walls).

    Repulsion gives f ∥ d, so compression is positive. This is LAMMPS' pair virial / V with
    the sign of ``compute pressure NULL virial``; LAMMPS' off-diagonal pxy, pxz, pyz are
    Σ d_x f_y, Σ d_x f_z, Σ d_y f_z, i.e. σ[1,0], σ[2,0], σ[2,1] of this (unsymmetrised)
    tensor. Attraction-only fine contacts carry force and are included. With the wall term and
    V the volume enclosed by the walls this is the Love–Weber stress of the whole cell, which
    at static equilibrium equals the wall stresses (fix tropdem/cell).
    """
    total = contacts.force.T @ contacts.branch
    if boundary is not None:
        total = total + boundary
    return total / float(volume)


def invariants(sigma: np.ndarray) -> dict[str, float]:
    """p = tr σ/3, principal values s1 ≥ s2 ≥ s3 of the symmetric part, q = s1 − s3 (≥ 0) and the
    signed axisymmetric deviator q_axi = σ_zz − (σ_xx + σ_yy)/2 (negative in extension); Pa."""
    sym = 0.5 * (sigma + sigma.T)
    s3, s2, s1 = np.linalg.eigvalsh(sym)
    p, q_axi = axisymmetric_pq(sigma[0, 0], sigma[1, 1], sigma[2, 2])
    return {"p": float(p), "q": float(s1 - s3), "q_axi": float(q_axi),
            "s1": float(s1), "s2": float(s2), "s3": float(s3)}


# the share of q is left out (NaN) where |q| of the ball–ball contacts is below this fraction
# of their p: near an isotropic state, or where q crosses zero in a cyclic test, q_phase/q
# has no meaning (a ratio of two small numbers)
Q_SHARE_MIN = 0.05


def phase_shares(p_coarse, q_coarse, p_fine, q_fine) -> dict[str, np.ndarray | float]:
    """Which phase carries the stress: the share of p and of q of the ball–ball contacts
    carried by the coarse and by the fine contacts, from their partial Love–Weber stresses
    (p = tr σ/3 and the axisymmetric q = σzz − (σxx + σyy)/2, both linear in σ, so the
    phases' p and q add up to those of all ball–ball contacts: the shares of a quantity sum
    to 1). Scalars or arrays; the share of p is NaN where p_coarse + p_fine = 0, that of q
    where |q_coarse + q_fine| < Q_SHARE_MIN |p_coarse + p_fine| (see Q_SHARE_MIN). The one
    implementation for the dump frames (tables.contact_row) and the thermo columns
    (compute contact/phases' pc qc pf qf, plots)."""
    pc, qc, pf, qf = (np.asarray(v, dtype=float) for v in (p_coarse, q_coarse, p_fine, q_fine))
    p, q = pc + pf, qc + qf
    with np.errstate(divide="ignore", invalid="ignore"):
        ok_p = p != 0
        ok_q = np.abs(q) >= Q_SHARE_MIN * np.abs(p)
        ok_q &= q != 0
        out = {"share_p_coarse": np.where(ok_p, pc / np.where(ok_p, p, 1.0), np.nan),
               "share_p_fine": np.where(ok_p, pf / np.where(ok_p, p, 1.0), np.nan),
               "share_q_coarse": np.where(ok_q, qc / np.where(ok_q, q, 1.0), np.nan),
               "share_q_fine": np.where(ok_q, qf / np.where(ok_q, q, 1.0), np.nan)}
    return {k: (float(v) if v.ndim == 0 else v) for k, v in out.items()}
