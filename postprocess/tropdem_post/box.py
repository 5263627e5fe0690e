"""Simulation box of one dump frame (lengths in m)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Box:
    """Orthogonal or restricted-triclinic LAMMPS box.

    ``lo``/``hi`` are the box edges (m) with the tilt removed, ``tilt`` = (xy, xz, yz) (m),
    ``periodic`` the per-axis flags from the BOX BOUNDS line (``pp`` = periodic).
    """

    lo: np.ndarray
    hi: np.ndarray
    tilt: np.ndarray
    periodic: tuple[bool, bool, bool]

    @property
    def lengths(self) -> np.ndarray:
        """Edge lengths (lx, ly, lz) in m."""
        return self.hi - self.lo

    @property
    def volume(self) -> float:
        """Box volume in m³ (lx·ly·lz, also for a tilted box)."""
        return float(np.prod(self.lengths))

    @classmethod
    def from_dump(cls, flags: list[str], rows: np.ndarray) -> "Box":
        """Build from the words after ``ITEM: BOX BOUNDS`` and its three rows of numbers.

        A tilted box's rows hold the *bounding* box plus a tilt factor; LAMMPS' dump manual
        gives the inverse below to recover the box edges.
        """
        bounds = np.asarray(rows, dtype=float)
        if bounds.shape[1] == 3:
            xy, xz, yz = bounds[:, 2]
            lo = bounds[:, 0] - [min(0.0, xy, xz, xy + xz), min(0.0, yz), 0.0]
            hi = bounds[:, 1] - [max(0.0, xy, xz, xy + xz), max(0.0, yz), 0.0]
            tilt = np.array([xy, xz, yz])
        else:
            lo, hi, tilt = bounds[:, 0].copy(), bounds[:, 1].copy(), np.zeros(3)
        words = [w for w in flags if w not in ("xy", "xz", "yz")]
        periodic = tuple(w == "pp" for w in (words + ["pp"] * 3)[:3])
        return cls(lo=lo, hi=hi, tilt=tilt, periodic=periodic)  # type: ignore[arg-type]
