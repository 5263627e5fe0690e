"""tropdem_packing: the grading, the classes, the placement and the overlaps of the data file it
writes, checked from the file (pair_styles/doc/tropdem_packing.md)."""
from __future__ import annotations

import hashlib

import numpy as np
import pytest

from tests.helpers.lmprun import error_line, run_lmp

HEAD = "units si\natom_style sphere\n"


def generate(tmp_path, args: str, name: str = "p.data"):
    run_lmp(HEAD + f"tropdem_packing {name} {args}\n", tmp_path)
    return tmp_path / name


def read(path):
    """types, diameters, positions, cube edge of a tropdem_packing data file."""
    lines = path.read_text().splitlines()
    L = float(next(ln for ln in lines if ln.endswith("xlo xhi")).split()[1])
    n = int(next(ln for ln in lines if ln.endswith(" atoms")).split()[0])
    k = next(i for i, ln in enumerate(lines) if ln.startswith("Atoms"))
    rows = np.array([ln.split() for ln in lines[k + 2:k + 2 + n]], dtype=float)
    assert (rows[:, 0] == np.arange(1, n + 1)).all()
    return rows[:, 1].astype(int), rows[:, 2], rows[:, 4:7], L


def gaps(d, x, L):
    """Gap of every pair i < j (minimum image in the periodic cube)."""
    dx = x[None, :, :] - x[:, None, :]
    dx -= L * np.round(dx / L)
    g = np.sqrt((dx ** 2).sum(-1)) - 0.5 * (d[:, None] + d[None, :])
    i, j = np.triu_indices(len(d), 1)
    return i, j, g[i, j]


# the data files of these commands, written by the generator before it was split into
# parse/sample/place/overlap/write steps: any change of the sampling, the placement or the order
# of the random numbers changes them (intended changes must update the digests)
PINNED = [
    ("n 800 grading loguniform dmin 4e-3 ratio 10 overlaps 80 fraction 0.3 seed 3 types 4",
     "635bef7c757ebf2d9b0c1678a7a534ccde3f31229bf3d1beccde51a2e8025a10"),
    ("n 30 ratio 1 seed 1 fraction 0.2",
     "7ccab07b22c00abfe13c572c1479a4e2e090e1ec540701106844798a754a6cba"),
]


@pytest.mark.parametrize("args, digest", PINNED)
def test_same_seed_same_file(tmp_path, args, digest):
    path = generate(tmp_path, args)
    assert hashlib.sha256(path.read_bytes()).hexdigest() == digest


def test_overlaps_are_exactly_those_asked_for(tmp_path):
    t, d, x, L = read(generate(tmp_path, "n 400 overlaps 40 depth 0.3 fraction 0.3 seed 9"))
    assert L ** 3 * 0.3 == pytest.approx(np.sum(np.pi / 6 * d ** 3), rel=1e-12)
    assert (x >= 0).all() and (x < L).all()
    i, j, g = gaps(d, x, L)
    ov = g < 0
    assert ov.sum() == 40
    # each overlap 0.3 of the smaller radius, each sphere in one overlapping pair at most
    np.testing.assert_allclose(-g[ov], 0.3 * 0.5 * np.minimum(d[i[ov]], d[j[ov]]), rtol=1e-9)
    members = np.concatenate([i[ov], j[ov]])
    assert len(np.unique(members)) == 80
    # the diameters: largest first, between dmin and dmin ratio (defaults 4 mm, 10)
    assert (np.diff(d) <= 0).all() and d.min() >= 4e-3 and d.max() <= 40e-3 * (1 + 1e-12)


def test_classes_are_the_discrete_loguniform_grading(tmp_path):
    n, K = 1000, 8
    t, d, x, L = read(generate(tmp_path, f"n {n} dmin 4e-3 ratio 10 classes {K} seed 4"))
    dk = 4e-3 * 10.0 ** (np.arange(K) / (K - 1))
    # one diameter per class, type k + 1 for class k (smallest first), largest placed first
    for k in range(K):
        assert set(d[t == k + 1].tolist()) <= {float(dk[k])}
    assert (np.diff(t) <= 0).all()
    # equal mass per class: numbers proportional to d^-3, rounded by largest remainder
    exact = n * dk ** -3 / np.sum(dk ** -3)
    counts = np.floor(exact).astype(int)
    counts[np.argsort(-(exact - counts), kind="stable")[:n - counts.sum()]] += 1
    assert np.bincount(t, minlength=K + 1)[1:].tolist() == counts.tolist()
    mass = np.array([np.sum(d[t == k + 1] ** 3) for k in range(K)])
    assert np.abs(mass - mass.mean()).max() <= dk[-1] ** 3      # within one sphere of a class
    i, j, g = gaps(d, x, L)
    assert g.min() > 0                                           # no overlap asked, none made


@pytest.mark.parametrize("args, words", [
    ("n 10 classes 3 grading g.txt", "'classes' needs 'grading loguniform'"),
    ("n 10 classes 3 types 2", "'types' must be left out or equal 'classes'"),
    ("n 10 classes -1", "'classes' must be >= 0"),
])
def test_bad_classes(tmp_path, args, words):
    proc = run_lmp(HEAD + f"tropdem_packing p.data {args}\n", tmp_path, check=False)
    assert proc.returncode != 0 and words in error_line(proc)
