"""Contact counts, rattlers (0 or 1 touching contact) and Z, Z_m (Eqs. 12–13) by hand."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

from tropdem_post import (InputError, contact_counts, contacts_from_arrays, coordination,
                          rattlers, touching_counts)


def bonds(pairs, phase, gap):
    """Contacts for (id1, id2) pairs along x (geometry is irrelevant to counting)."""
    m = len(pairs)
    ids = np.array(pairs).reshape(m, 2)
    return contacts_from_arrays(ids[:, 0], ids[:, 1], phase, gap, np.ones(m),
                                np.tile([1.0, 0, 0], (m, 1)), np.tile([1e-3, 0, 0], (m, 1)))


def test_chain_with_attraction_only_contact_and_isolated_particle():
    # 1-2 coarse touching, 2-3 fine touching, 3-4 fine attraction only (g > 0); 5 alone
    ids = np.array([1, 2, 3, 4, 5])
    c = bonds([(1, 2), (2, 3), (3, 4)], phase=[1, 2, 2], gap=[-1e-5, -1e-5, 2e-4])
    assert touching_counts(ids, c).tolist() == [1, 2, 1, 0, 0]
    # 3 has one touching and one attraction-only contact: still a rattler
    assert rattlers(ids, c).tolist() == [True, False, True, True, True]
    z = coordination(ids, c)
    assert z["n_rattlers"] == 4
    assert z["Z"] == pytest.approx(2 * 2 / 5)
    assert z["Zm"] == pytest.approx(2 * 2 / (5 - 4))
    assert z["Z_coarse"] == pytest.approx(2 * 1 / 5)
    assert z["Zm_coarse"] == pytest.approx(2.0)
    assert z["Z_fine"] == pytest.approx(2 * 1 / 5)
    assert z["Zm_fine"] == pytest.approx(2.0)
    counts = contact_counts(c)
    assert (counts["n_contacts"], counts["n_contacts_coarse"], counts["n_contacts_fine"],
            counts["n_attraction"], counts["fine_fraction"]) == (2, 1, 1, 1, 0.5)


def test_triangle_with_a_pendant_particle():
    # triangle 1-2-3 plus 3-4: counts 2, 2, 3, 1 -> particle 4 (one contact) is the rattler
    ids = np.array([4, 3, 2, 1])                 # order of the dump is arbitrary
    c = bonds([(1, 2), (2, 3), (3, 1), (3, 4)], phase=[1, 1, 2, 2], gap=-1e-5)
    assert touching_counts(ids, c).tolist() == [1, 3, 2, 2]
    z = coordination(ids, c)
    assert z["n_rattlers"] == 1
    assert z["Z"] == pytest.approx(2.0)
    assert z["Zm"] == pytest.approx(8 / 3)
    assert z["Zm_coarse"] == pytest.approx(4 / 3)
    assert z["Zm_fine"] == pytest.approx(4 / 3)


def test_all_rattlers_gives_nan_mechanical_coordination():
    z = coordination(np.array([1, 2]), bonds([(1, 2)], phase=[1], gap=[-1e-5]))
    assert z["n_rattlers"] == 2 and z["Z"] == pytest.approx(1.0) and np.isnan(z["Zm"])


def test_contact_with_unknown_particle_is_bad_input():
    with pytest.raises(InputError, match="particle 9, absent"):
        touching_counts(np.array([1, 2]), bonds([(1, 9)], phase=[1], gap=[-1e-5]))
