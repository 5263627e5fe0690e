"""Fabric tensor of contact normals and its anisotropy (dimensionless)."""
from __future__ import annotations

import numpy as np

from .contacts import ContactFrame


def fabric_tensor(normals: np.ndarray, weights: np.ndarray | None = None) -> np.ndarray:
    """F_ij = Σ w n_i n_j / Σ w over unit normals (M, 3); plain average when ``weights`` is None.
    NaN for an empty set. Trace is 1."""
    w = np.ones(len(normals)) if weights is None else np.asarray(weights, dtype=float)
    total = w.sum()
    if len(normals) == 0 or total <= 0.0:
        return np.full((3, 3), np.nan)
    return (normals * w[:, None]).T @ normals / total


def anisotropy(fabric: np.ndarray) -> float:
    """A = 3(F_zz − F_xx)/(F_zz + 2F_xx) (paper Eq. 11, axisymmetric about z), with
    F_xx := (F_xx + F_yy)/2 so that a sample that is not exactly axisymmetric still gets one
    lateral value. 0 for isotropy, 3 for all normals along z, −1.5 for all along x."""
    lateral = 0.5 * (fabric[0, 0] + fabric[1, 1])
    return float(3.0 * (fabric[2, 2] - lateral) / (fabric[2, 2] + 2.0 * lateral))


def contact_fabric(contacts: ContactFrame, weighted: bool = False) -> np.ndarray:
    """Fabric over the *touching* contacts (g < 0) of a set; ``weighted`` weights each normal
    by its linear normal force fn."""
    touching = contacts.select(contacts.touching)
    return fabric_tensor(touching.normals, touching.fn if weighted else None)
