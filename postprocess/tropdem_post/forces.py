"""Normal-force statistics of a contact set (N)."""
from __future__ import annotations

import numpy as np

from .contacts import ContactFrame


def strong_mask(contacts: ContactFrame) -> np.ndarray:
    """Strong network: touching contacts whose fn exceeds the mean fn of all touching contacts
    of the set (Radjai's split); the weak network is the other touching contacts."""
    touch = contacts.touching
    mean = contacts.fn[touch].mean() if touch.any() else np.inf
    return touch & (contacts.fn > mean)


def normal_force_stats(contacts: ContactFrame) -> dict[str, float]:
    """Mean, standard deviation and maximum of fn over touching contacts (N); NaN if none."""
    fn = contacts.fn[contacts.touching]
    if fn.size == 0:
        return {"fn_mean": np.nan, "fn_std": np.nan, "fn_max": np.nan}
    return {"fn_mean": float(fn.mean()), "fn_std": float(fn.std()), "fn_max": float(fn.max())}


def normal_force_distribution(contacts: ContactFrame, bins: int | np.ndarray = 40
                              ) -> tuple[np.ndarray, np.ndarray]:
    """Probability density of fn/⟨fn⟩ over touching contacts: (bin centres, density)."""
    fn = contacts.fn[contacts.touching]
    if fn.size == 0:
        return np.array([]), np.array([])
    density, edges = np.histogram(fn / fn.mean(), bins=bins, density=True)
    return 0.5 * (edges[1:] + edges[:-1]), density
