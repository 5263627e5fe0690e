"""Fabric tensor and anisotropy A (Eq. 11) on contact sets whose answer is known by hand."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

from tropdem_post import anisotropy, contact_fabric, contacts_from_arrays, fabric_tensor
from tropdem_post.forces import strong_mask

X, Y, Z = np.eye(3)


def contacts(normals, phase, gap, fn):
    """Contacts along the given normals (branch 1 mm), force fn along the normal."""
    n = np.atleast_2d(np.asarray(normals, dtype=float))
    m = len(n)
    fn = np.broadcast_to(np.asarray(fn, dtype=float), (m,))
    return contacts_from_arrays(np.arange(m), np.arange(m) + m, np.broadcast_to(phase, (m,)),
                                np.broadcast_to(gap, (m,)), fn, n * fn[:, None], n * 1e-3)


def test_isotropic_normals_give_zero_anisotropy_within_sampling_error():
    n = np.random.default_rng(12345).normal(size=(100_000, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    F = fabric_tensor(n)
    # trace 1 and F_xx := (F_xx + F_yy)/2 make A = 4.5 F_zz - 1.5; for uniform normals
    # Var(n_z^2) = 1/5 - 1/9 = 4/45, so the standard error of A is 4.5 sqrt(4/45/N)
    sigma_a = 4.5 * np.sqrt(4.0 / 45.0 / len(n))
    assert abs(anisotropy(F)) < 4 * sigma_a
    assert np.allclose(F, np.eye(3) / 3, atol=4 * np.sqrt(4.0 / 45.0 / len(n)))


def test_stretched_normals_are_detected_beyond_that_error():
    n = np.random.default_rng(1).normal(size=(100_000, 3)) * [1.0, 1.0, 1.2]
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    assert anisotropy(fabric_tensor(n)) > 40 * 4.5 * np.sqrt(4.0 / 45.0 / len(n))


@pytest.mark.parametrize("normals, F_expected, A_expected", [
    ([Z] * 7, np.diag([0, 0, 1.0]), 3.0),
    ([-Z, Z, Z], np.diag([0, 0, 1.0]), 3.0),            # n and -n are the same direction
    ([X] * 4, np.diag([1.0, 0, 0]), -1.5),              # F_xx := (1 + 0)/2 = 0.5
    ([Y] * 4, np.diag([0, 1.0, 0]), -1.5),
    ([X, X, Z, Z], np.diag([0.5, 0, 0.5]), 0.75),       # 3 (0.5 - 0.25) / (0.5 + 0.5)
])
def test_aligned_normals(normals, F_expected, A_expected):
    F = fabric_tensor(np.array(normals, dtype=float))
    assert np.allclose(F, F_expected)
    assert anisotropy(F) == pytest.approx(A_expected)


def test_fabric_per_phase_counts_only_touching_contacts():
    # coarse along x, fine along z, and fine attraction-only pairs (g > 0) along y
    c = contacts([X, X, Z, Z, Z, Y, Y], phase=[1, 1, 2, 2, 2, 2, 2],
                 gap=[-1e-5] * 5 + [1e-4] * 2, fn=[1, 1, 1, 1, 1, 0, 0])
    assert np.allclose(contact_fabric(c.of_phase("coarse")), np.diag([1.0, 0, 0]))
    assert np.allclose(contact_fabric(c.of_phase("fine")), np.diag([0, 0, 1.0]))
    assert np.allclose(contact_fabric(c), np.diag([0.4, 0, 0.6]))
    assert anisotropy(contact_fabric(c)) == pytest.approx(3 * (0.6 - 0.2) / (0.6 + 0.4))


def test_empty_phase_gives_nan():
    c = contacts([X], phase=1, gap=-1e-5, fn=1.0)
    assert np.isnan(contact_fabric(c.of_phase("fine"))).all()
    assert np.isnan(anisotropy(contact_fabric(c.of_phase("fine"))))


def test_force_weighted_fabric_and_strong_weak_split():
    c = contacts([Z, X, X], phase=1, gap=-1e-5, fn=[4.0, 1.0, 1.0])
    # weights 4, 1, 1 over 6: F = diag(2/6, 0, 4/6); A = 3 (4/6 - 1/6) / (4/6 + 2/6) = 1.5
    Fw = contact_fabric(c, weighted=True)
    assert np.allclose(Fw, np.diag([1 / 3, 0, 2 / 3]))
    assert anisotropy(Fw) == pytest.approx(1.5)
    strong = strong_mask(c)                      # mean fn = 2: only the z contact is strong
    assert strong.tolist() == [True, False, False]
    assert anisotropy(contact_fabric(c.select(strong))) == pytest.approx(3.0)
    assert anisotropy(contact_fabric(c.select(~strong))) == pytest.approx(-1.5)
