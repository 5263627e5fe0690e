"""Lab-test variables over a run's series (one value per frame); SI, compression positive."""
from __future__ import annotations

import numpy as np


def void_ratio(volume: np.ndarray, solid_volume: np.ndarray) -> np.ndarray:
    """e = V/V_s − 1 (cell volume and Σ 4/3 π R³, both m³)."""
    return np.asarray(volume, dtype=float) / np.asarray(solid_volume, dtype=float) - 1.0


def strains_from_box(lz: np.ndarray, volume: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Engineering strains from the first frame: ε_a = 1 − L_z/L_z0, ε_v = 1 − V/V0."""
    lz, volume = np.asarray(lz, dtype=float), np.asarray(volume, dtype=float)
    return 1.0 - lz / lz[0], 1.0 - volume / volume[0]


def axisymmetric_pq(sxx, syy, szz):
    """Mean stress p = (σxx + σyy + σzz)/3 and the signed axisymmetric deviator
    q = σzz − (σxx + σyy)/2 (negative in extension), Pa; arrays, Series or scalars. The one
    implementation for the thermo columns (tables) and a stress tensor (stress.invariants)."""
    return (sxx + syy + szz) / 3.0, szz - 0.5 * (sxx + syy)


def k0(sxx: np.ndarray, syy: np.ndarray, szz: np.ndarray) -> np.ndarray:
    """Coefficient of earth pressure K0 = σ'h / σ'v with σ'h = (σxx + σyy)/2, σ'v = σzz; NaN
    where σzz ≤ 0."""
    sh = 0.5 * (np.asarray(sxx, dtype=float) + np.asarray(syy, dtype=float))
    sv = np.asarray(szz, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sv > 0, sh / np.where(sv > 0, sv, 1.0), np.nan)


def ocr(sv: np.ndarray) -> np.ndarray:
    """Over-consolidation ratio of a one-dimensional stress history: the largest σ'v so far
    over the current σ'v (1 while loading, > 1 after unloading); NaN where σ'v ≤ 0 or
    unknown (rows before the first finite σ'v)."""
    v = np.asarray(sv, dtype=float)
    most = np.fmax.accumulate(np.where(np.isfinite(v), v, -np.inf))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((v > 0) & np.isfinite(most), most / np.where(v > 0, v, 1.0), np.nan)


def cycles_done(n_cycles: np.ndarray, tol: float | None = None) -> int:
    """Whole cycles completed by the end of a run: floor(max n) unless max n falls within
    ``tol`` (default: the largest change of n between rows) below an integer — the last row
    may precede the end of the last cycle by up to one output interval."""
    n = np.asarray(n_cycles, dtype=float)
    n = n[np.isfinite(n)]
    if n.size == 0:
        return 0
    if tol is None:
        tol = float(np.max(np.abs(np.diff(n)), initial=0.0)) * 1.01 + 1e-6
    return int(np.floor(n.max() + tol))


def excess_pore_pressure(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Δu = Δp_total − Δp' in an undrained test whose total-stress path has slope 1/3 in q–p
    (constant cell pressure), so Δp_total = Δq/3, both from the first frame (Pa)."""
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    return (q - q[0]) / 3.0 - (p - p[0])


def strain_reversals(ea: np.ndarray, rel_tol: float = 1e-9) -> np.ndarray:
    """Frames where the axial-strain rate changes sign (the peaks of a cyclic test); steps
    with |Δε_a| below rel_tol·max|Δε_a| are ignored."""
    d = np.diff(np.asarray(ea, dtype=float))
    sign = np.where(np.abs(d) > rel_tol * np.abs(d).max(initial=0.0), np.sign(d), 0.0)
    # carry the last non-zero sign over pauses so a hold at a peak counts once
    last = np.maximum.accumulate(np.where(sign != 0, np.arange(sign.size), 0))
    sign = sign[last]
    return np.flatnonzero((sign[1:] * sign[:-1]) < 0) + 1


def cycle_count(ea: np.ndarray, amplitude: float | None = None) -> np.ndarray:
    """Number of strain cycles done, continuous: strain path travelled / (4 × amplitude).
    Without ``amplitude`` it is the median |ε_a − ε_a0| at the strain reversals."""
    ea = np.asarray(ea, dtype=float)
    if amplitude is None:
        peaks = strain_reversals(ea)
        amplitude = float(np.median(np.abs(ea[peaks] - ea[0]))) if peaks.size else np.ptp(ea)
    if not amplitude:
        return np.zeros_like(ea)
    path = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(ea)))])
    return path / (4.0 * amplitude)


def cycle_count_from_period(step: np.ndarray, period: float) -> np.ndarray:
    """Number of cycles done for a loading period given in timesteps."""
    step = np.asarray(step, dtype=float)
    return (step - step[0]) / float(period)


def cycle_index(n_cycles: np.ndarray) -> np.ndarray:
    """Cycle a frame belongs to, from 1: frames with n_cycles in (k−1, k] are in cycle k."""
    return np.maximum(1, np.ceil(np.asarray(n_cycles) - 1e-9)).astype(np.int64)
