"""Love–Weber stress of a contact set (Pa, compression positive)."""
from __future__ import annotations

import numpy as np

from .contacts import ContactFrame


def stress_from_contacts(contacts: ContactFrame, volume: float) -> np.ndarray:
    """σ_ij = (1/V) Σ_c f_i d_j, f = force on particle 1 (N), d = x1 − x2 (m), V in m³.

    Repulsion gives f ∥ d, so compression is positive. This is LAMMPS' pair virial / V with
    the sign of ``compute pressure NULL virial``; LAMMPS' off-diagonal pxy, pxz, pyz are
    Σ d_x f_y, Σ d_x f_z, Σ d_y f_z, i.e. σ[1,0], σ[2,0], σ[2,1] of this (unsymmetrised)
    tensor. Attraction-only fine contacts carry force and are included.
    """
    return contacts.force.T @ contacts.branch / float(volume)


def invariants(sigma: np.ndarray) -> dict[str, float]:
    """p = tr σ/3, principal values s1 ≥ s2 ≥ s3 of the symmetric part, q = s1 − s3 (≥ 0) and the
    signed axisymmetric deviator q_axi = σ_zz − (σ_xx + σ_yy)/2 (negative in extension); Pa."""
    sym = 0.5 * (sigma + sigma.T)
    s3, s2, s1 = np.linalg.eigvalsh(sym)
    return {"p": float(np.trace(sigma) / 3.0), "q": float(s1 - s3),
            "q_axi": float(sigma[2, 2] - 0.5 * (sigma[0, 0] + sigma[1, 1])),
            "s1": float(s1), "s2": float(s2), "s3": float(s3)}
