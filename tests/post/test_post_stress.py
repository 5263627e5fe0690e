"""Love–Weber stress on contact sets worked by hand (Pa, compression positive)."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

from tropdem_post import contacts_from_arrays, invariants, stress_from_contacts

V = 1e-6                      # 1 cm³


def pair(force, branch, phase=1, gap=-1e-4, fn=10.0):
    return contacts_from_arrays([1], [2], [phase], [gap], [fn], [force], [branch])


def test_two_particles_along_z():
    # R1 = R2 = 1 mm, centres 1.9 mm apart on z: overlap 0.1 mm; 10 N pushes particle 1 up
    sigma = stress_from_contacts(pair([0, 0, 10.0], [0, 0, 1.9e-3]), V)
    expected = np.zeros((3, 3))
    expected[2, 2] = 10.0 * 1.9e-3 / V          # 19 000 Pa
    assert np.allclose(sigma, expected, rtol=1e-12, atol=0)
    inv = invariants(sigma)
    assert inv["p"] == pytest.approx(19000.0 / 3)
    assert inv["q"] == pytest.approx(19000.0)
    assert inv["q_axi"] == pytest.approx(19000.0)
    assert (inv["s1"], inv["s2"], inv["s3"]) == pytest.approx((19000.0, 0.0, 0.0), abs=1e-9)


def test_labelling_the_pair_the_other_way_gives_the_same_stress():
    a = stress_from_contacts(pair([1.0, 2.0, 10.0], [0.2e-3, 0, 1.9e-3]), V)
    b = stress_from_contacts(pair([-1.0, -2.0, -10.0], [-0.2e-3, 0, -1.9e-3]), V)
    assert np.allclose(a, b, rtol=1e-14, atol=0)


def test_tangential_force_off_diagonal_and_principal_values():
    # 2 N of shear along x on particle 1: σ_xz = f_x d_z / V, σ_zx = f_z d_x / V = 0
    sigma = stress_from_contacts(pair([2.0, 0, 10.0], [0, 0, 1.9e-3]), V)
    assert sigma[0, 2] == pytest.approx(2.0 * 1.9e-3 / V)
    assert sigma[2, 0] == 0.0
    # symmetric part in the x-z plane [[0, b], [b, a]], a = 19000, b = 1900
    a, b = 19000.0, 1900.0
    root = np.sqrt(a * a + 4 * b * b)
    inv = invariants(sigma)
    assert inv["s1"] == pytest.approx((a + root) / 2)
    assert inv["s3"] == pytest.approx((a - root) / 2)
    assert inv["q"] == pytest.approx(root)


def test_attraction_only_contact_is_tensile():
    # fine pair 0.1 mm apart: attraction 0.5 N pulls particle 1 towards particle 2 (-z)
    sigma = stress_from_contacts(pair([0, 0, -0.5], [0, 0, 2.1e-3], phase=2, gap=1e-4, fn=0.0), V)
    assert sigma[2, 2] == pytest.approx(-0.5 * 2.1e-3 / V)


def test_phase_split_adds_up():
    c = contacts_from_arrays([1, 2, 3], [2, 3, 4], [1, 2, 2], [-1e-4, -1e-4, 1e-4], [10, 5, 0],
                             [[10, 0, 0], [0, 0, 5], [0, -0.5, 0]],
                             [[2e-3, 0, 0], [0, 0, 2e-3], [0, 2.1e-3, 0]])
    coarse = stress_from_contacts(c.of_phase("coarse"), V)
    fine = stress_from_contacts(c.of_phase("fine"), V)
    assert np.allclose(coarse, np.diag([20000.0, 0, 0]))
    assert np.allclose(fine, np.diag([0, -1050.0, 10000.0]))
    assert np.allclose(coarse + fine, stress_from_contacts(c, V), rtol=1e-14, atol=0)


def test_zero_interaction_rows_are_dropped():
    c = contacts_from_arrays([1, 1], [2, 3], [1, 0], [-1e-4, 2e-3], [10, 0],
                             [[0, 0, 10], [9, 9, 9]], [[0, 0, 1.9e-3], [1e-3, 1e-3, 1e-3]])
    assert len(c) == 1
    assert stress_from_contacts(c, V)[2, 2] == pytest.approx(19000.0)
