"""Series quantities: void ratio, excess pore pressure, strain reversals and cycle counts."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

from tropdem_post import labtest, particles_from_arrays


def test_void_ratio_from_solid_volume():
    # two spheres of 1 mm: V_s = 2 · 4/3 π (1e-3)³
    frame = particles_from_arrays([1, 2], [1e-3, 1e-3], [[0, 0, 0], [3e-3, 0, 0]])
    vs = 8.0 / 3.0 * np.pi * 1e-9
    assert frame.solid_volume == pytest.approx(vs)
    assert labtest.void_ratio(np.array([2 * vs, 1.5 * vs]), vs) == pytest.approx([1.0, 0.5])


def test_strains_from_box_are_compression_positive():
    ea, ev = labtest.strains_from_box(np.array([10.0, 9.0, 11.0]), np.array([100.0, 95.0, 102.0]))
    assert ea == pytest.approx([0.0, 0.1, -0.1])
    assert ev == pytest.approx([0.0, 0.05, -0.02])


def test_axisymmetric_p_and_q():
    # triaxial compression: σzz = 300 kPa, σxx = σyy = 100 kPa -> p' = 500/3 kPa, q = 200 kPa;
    # extension (σzz < σxx = σyy) gives a negative q
    p, q = labtest.axisymmetric_pq(np.array([100e3, 100e3]), np.array([100e3, 100e3]),
                                   np.array([300e3, 40e3]))
    np.testing.assert_allclose(p, [500e3 / 3, 80e3])
    np.testing.assert_allclose(q, [200e3, -60e3])


def test_excess_pore_pressure_total_path_of_slope_one_third():
    p = np.array([100e3, 90e3, 80e3])
    q = np.array([0.0, 30e3, 60e3])
    # Δu = Δq/3 − Δp': 10 + 10 kPa, then 20 + 20 kPa
    assert labtest.excess_pore_pressure(p, q) == pytest.approx([0.0, 20e3, 40e3])


TRIANGLE = np.array([0, .5, 1, .5, 0, -.5, -1, -.5, 0, .5, 1]) * 1e-2


def test_reversals_of_a_triangle_wave():
    assert labtest.strain_reversals(TRIANGLE).tolist() == [2, 6]
    # a hold at a peak is one reversal (at its last frame), not two
    held = np.array([0, .5, 1, 1, 1, .5, 0, -.5, -1, -1, -.5, 0])
    assert labtest.strain_reversals(held).tolist() == [4, 9]     # the frame where it turns
    assert labtest.strain_reversals(np.linspace(0, 1, 5)).size == 0


def test_cycle_count_from_strain_path():
    # each step travels a/2 of a cycle path of 4a: n = k/8; frame 8 closes cycle 1
    n = labtest.cycle_count(TRIANGLE)
    assert n == pytest.approx(np.arange(11) / 8)
    assert labtest.cycle_index(n).tolist() == [1] * 9 + [2, 2]
    assert labtest.cycle_count(TRIANGLE, amplitude=0.5e-2) == pytest.approx(np.arange(11) / 4)


def test_cycle_count_from_period():
    n = labtest.cycle_count_from_period(np.array([1000, 1500, 2000, 2500]), period=1000)
    assert n == pytest.approx([0, 0.5, 1.0, 1.5])
    assert labtest.cycle_index(n).tolist() == [1, 1, 1, 2]


def test_ocr_of_a_loading_unloading_history():
    """OCR = largest σ'v so far / σ'v: 1 while σ'v grows (also after a dip is reloaded past its
    peak), 4 at a quarter of the peak; NaN where σ'v is unknown or not positive."""
    sv = np.array([np.nan, 100.0, 200.0, 400.0, 200.0, 100.0, 300.0, 500.0, 0.0])
    expect = np.array([np.nan, 1.0, 1.0, 1.0, 2.0, 4.0, 400 / 300, 1.0, np.nan])
    got = labtest.ocr(sv)
    assert np.allclose(got, expect, equal_nan=True)
