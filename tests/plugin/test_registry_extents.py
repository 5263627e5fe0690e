"""contact_registry freeze extents: the registry is PFC's contact list (docs/model.md §6,
pair_styles/doc/contact_registry.md).

Expectations derived by hand from the rule stated there (PFC 6, `ball tolerance`): ball i's
expanded extent is the axis-aligned cube of half-width h_i = R_i + s_i centred on it, with
s_i = distance + constant + extent * 2 R_i + velocity * max_k |v_ik| (defaults 0, 1/32, 0, 0);
a pair is registered iff |dx_k| <= h_i + h_j in x, y and z (dx: closest image), whatever it did
while recording. With the defaults H = h_i + h_j = (R_i + R_j)(1 + 1/16), so
- two spheres on an axis overlap in boxes up to a centre distance H (gap (R_i + R_j)/16);
- on a body diagonal every |dx_k| = d/sqrt(3): up to d = sqrt(3) H (gap ~0.84 (R_i + R_j));
- off-axis, every component must be within H (dx = H/2, dy > H is apart).
"""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from tests.helpers.lmprun import error_line, run_lmp
from tests.plugin.test_registry import (gaps, header, packing, periodic_preamble, read_registry,  # noqa: F401
                           stage, stages)

R1, R2 = 5e-3, 3e-3
EXT = 1.0 / 32.0                 # PFC's default extent tolerance
EPS = 1e-6                       # relative step just inside / just outside a threshold
SPACING = 0.05                   # pairs 50 mm apart: no boxes of different pairs overlap


def expected_pairs(x, r, v, tol, L=None):
    """Independent O(N^2) box-overlap test (minimum image when L is given)."""
    s = (tol.get("distance", 0.0) + tol.get("constant", 0.0) + tol.get("extent", EXT) * 2 * r
         + tol.get("velocity", 0.0) * np.abs(v).max(axis=1))
    h = r + s
    out = []
    for i in range(len(x)):
        for j in range(i + 1, len(x)):
            d = x[j] - x[i]
            if L is not None:
                d = d - L * np.round(d / L)
            if np.all(np.abs(d) <= h[i] + h[j]):
                out.append((i + 1, j + 1))
    return out


def H(ri=R1, rj=R2, ext=EXT):
    return (ri + rj) * (1 + 2 * ext)


# pair name -> offset of sphere 2 from sphere 1 (radii R1, R2), and whether the boxes overlap
GEOMETRY = {
    "axis_in": ((H() * (1 - EPS), 0.0, 0.0), True),
    "axis_out": ((H() * (1 + EPS), 0.0, 0.0), False),
    "axis_y_in": ((0.0, -H() * (1 - EPS), 0.0), True),
    "diag_in": (tuple(c * H() * (1 - EPS) for c in (1, 1, -1)), True),
    "diag_out": (tuple(c * H() * (1 + EPS) for c in (1, 1, -1)), False),
    "offaxis_out": ((0.5 * H(), H() * (1 + EPS), 0.0), False),
}


def test_geometry_thresholds_by_hand():
    """The diagonal pair overlaps in boxes at a larger centre distance than the axis pair, and
    beyond any sphere-distance rule with the same tolerance (the test below can tell them)."""
    s_sum = EXT * 2 * (R1 + R2)
    (ax, _, _), _ = GEOMETRY["axis_in"]
    assert ax - R1 - R2 == pytest.approx(s_sum, rel=1e-4)           # gap (R1 + R2)/16 = 0.5 mm
    d_diag = math.dist((0, 0, 0), GEOMETRY["diag_in"][0])
    assert d_diag == pytest.approx(math.sqrt(3) * H(), rel=1e-5)    # 14.7 mm vs 8.5 mm on axis
    assert d_diag - R1 - R2 > 10 * s_sum


def geometry_atoms():
    atoms = []
    for k, (name, (off, _)) in enumerate(GEOMETRY.items()):
        y = k * SPACING
        atoms.append((2 * k + 1, 0.0, y, 0.0, R1))
        atoms.append((2 * k + 2, off[0], y + off[1], off[2], R2))
    return atoms


def freeze_counts(proc):
    m = re.search(r"frozen by expanded extents .*?: (\d+) coarse pairs registered \((\d+) of them "
                  r"touched while recording, (\d+) never touched\); (\d+) pairs that touched "
                  r"dropped", proc.stdout)
    assert m, proc.stdout[-2000:]
    return tuple(int(g) for g in m.groups())


@pytest.mark.parametrize("boundary", ["m m m", "p p p"])
def test_two_spheres_axis_and_diagonal(tmp_path, boundary):
    """Pairs just inside / just outside the box overlap, on an axis, on a body diagonal and off
    an axis; in the wall cell's boundaries (m: shrink-wrapped) and in a periodic box."""
    atoms = geometry_atoms()
    script = (header(atoms, box=0.4, boundary=boundary) + "contact_registry record\n"
              + "contact_registry freeze extents\ncontact_registry write reg.txt\n")
    proc = run_lmp(script, tmp_path)
    want = [(2 * k + 1, 2 * k + 2) for k, (_, (_, inside)) in enumerate(GEOMETRY.items()) if inside]
    got = read_registry(tmp_path / "reg.txt")
    names = list(GEOMETRY)
    assert got == want, ("registered", [names[(a - 1) // 2] for a, _ in got],
                         "expected", [names[(a - 1) // 2] for a, _ in want])
    # nothing touched: every registered pair is new
    assert freeze_counts(proc) == (len(want), 0, len(want), 0)


TOLS = [
    dict(extent=0.0),                                  # the bare bounding boxes
    dict(extent=0.1, constant=2e-4),
    dict(extent=0.0, distance=5e-4),
    dict(extent=0.0, velocity=1e-3),                   # s = 1e-3 s * max|v_k|
]
VEL1 = (0.3, -0.8, 0.1)        # m/s, sphere 1 of every pair: max component 0.8
VEL2 = (0.0, 0.2, 0.0)


@pytest.mark.parametrize("tol", TOLS, ids=lambda t: "-".join(f"{k}{v:g}" for k, v in t.items()))
def test_keywords(tmp_path, tol):
    """Each keyword enters s as stated: on an axis the pairs at H (1 -/+ 1e-6), H = R1 + R2 + s1 + s2
    with s from the keywords and the velocities of the spheres."""
    def s(r, vel):
        return (tol.get("distance", 0.0) + tol.get("constant", 0.0) + tol.get("extent", EXT) * 2 * r
                + tol.get("velocity", 0.0) * max(abs(c) for c in vel))
    Hk = R1 + R2 + s(R1, VEL1) + s(R2, VEL2)
    offsets = [(Hk * (1 - EPS), 0, 0), (Hk * (1 + EPS), 0, 0),
               (0, 0, Hk * (1 - EPS)), (0, 0, -Hk * (1 + EPS))]
    atoms = []
    for k, off in enumerate(offsets):
        atoms += [(2 * k + 1, 0.0, k * SPACING, 0.0, R1),
                  (2 * k + 2, off[0], k * SPACING + off[1], off[2], R2)]
    vel = "".join(f"set atom {2 * k + 1} vx {VEL1[0]} vy {VEL1[1]} vz {VEL1[2]}\n"
                  f"set atom {2 * k + 2} vx {VEL2[0]} vy {VEL2[1]} vz {VEL2[2]}\n"
                  for k in range(len(offsets)))
    kw = " ".join(f"{k} {v!r}" for k, v in tol.items())
    script = (header(atoms, box=0.4) + vel + "contact_registry record\n"
              + f"contact_registry freeze extents {kw}\ncontact_registry write reg.txt\n")
    run_lmp(script, tmp_path)
    assert read_registry(tmp_path / "reg.txt") == [(1, 2), (5, 6)]


def test_touched_and_moved_away_is_dropped(tmp_path):
    """PFC deletes a contact whose extents no longer overlap (the linear model does not keep
    it): a pair that touched while recording and is now apart beyond its boxes is not
    registered; one that touched and is within them is; one that never touched but whose boxes
    overlap is."""
    # (1,2) and (3,4) overlap by 10 um at the recording's force evaluation; (5,6) 3 mm apart
    touch = R1 + R2 - 1e-5
    atoms = [(1, 0.0, 0.0, 0.0, R1), (2, touch, 0.0, 0.0, R2),
             (3, 0.0, SPACING, 0.0, R1), (4, touch, SPACING, 0.0, R2),
             (5, 0.0, 2 * SPACING, 0.0, R1), (6, R1 + R2 + 3e-3, 2 * SPACING, 0.0, R2)]
    script = (header(atoms, box=0.4) + "contact_registry record\n" + stage("rec", dump=False)
              + "contact_registry write touched.txt\n"
              # (1,2) moved apart beyond the boxes (dx = 1.01 H), (3,4) separated but within
              # them (gap 0.25 mm < (R1 + R2)/16), (5,6) moved to within them without touching
              + f"set atom 2 x {1.01 * H()!r} y {0.5 * H()!r}\n"
              + f"set atom 4 x {(R1 + R2 + H()) / 2!r}\n"
              + f"set atom 6 x {R1 + R2 + 1e-4!r}\n"
              + "contact_registry freeze extents\ncontact_registry write reg.txt\n"
              + stage("frozen", dump=False))
    proc = run_lmp(script, tmp_path)
    assert read_registry(tmp_path / "touched.txt") == [(1, 2), (3, 4)]
    assert read_registry(tmp_path / "reg.txt") == [(3, 4), (5, 6)]
    assert freeze_counts(proc) == (2, 1, 1, 1)
    # nothing touches now; 2 pairs registered, not recording
    assert stages(proc)["frozen"] == (0, 0, 0, 2, 0)


def test_margin_would_keep_it(tmp_path):
    """Control for the test above: today's rule keeps the pair that touched and moved away."""
    touch = R1 + R2 - 1e-5
    atoms = [(1, 0.0, 0.0, 0.0, R1), (2, touch, 0.0, 0.0, R2)]
    script = (header(atoms, box=0.4) + "contact_registry record\nrun 0\n"
              + f"set atom 2 x {1.01 * H()!r} y {0.5 * H()!r}\n"
              + "contact_registry freeze\ncontact_registry write reg.txt\n")
    run_lmp(script, tmp_path)
    assert read_registry(tmp_path / "reg.txt") == [(1, 2)]


# ---------------------------------------------------------------------------------------------
# a periodic packing: images, ghosts, ranks, restart
# ---------------------------------------------------------------------------------------------

VTOL = 1e-3      # s: velocity tolerance, so that s differs from ball to ball beyond R


@pytest.mark.parametrize("nprocs", [1, 2, pytest.param(4, marks=pytest.mark.slow)])
def test_packing_ranks(tmp_path, packing, nprocs):
    """The registry of a periodic packing (no motion: the data file's positions and velocities)
    is the box-overlap set computed here under minimum image, the same file on 1, 2 and 4 ranks;
    it holds pairs that overlap only through a periodic boundary and pairs whose boxes overlap
    although their spheres are far apart."""
    src, x, r, v, L = packing
    (tmp_path / "pack.data").write_text((src / "pack.data").read_text())
    tol = dict(velocity=VTOL)
    want = expected_pairs(x, r, v, tol, L)
    g = gaps(x, r, L)
    assert any(np.any(np.abs(x[i - 1] - x[j - 1]) > L / 2) for i, j in want)   # through images
    assert sum(g[i - 1, j - 1] > 0.5 * (r[i - 1] + r[j - 1]) for i, j in want) >= 5   # far apart
    script = (periodic_preamble("pack.data") + "contact_registry record\n"
              + f"contact_registry freeze extents velocity {VTOL!r}\n"
              + "contact_registry write reg.txt\n")
    run_lmp(script, tmp_path, nprocs=nprocs)
    assert read_registry(tmp_path / "reg.txt") == want


@pytest.mark.slow
def test_restart_keeps_it_and_freeze_after_read_restart(tmp_path, packing):
    """A restart written while recording, read back on 2 ranks and frozen there, gives the same
    registry as the freeze in the first run; a restart written after the freeze holds it."""
    src, x, r, v, L = packing
    first = tmp_path / "first"
    first.mkdir()
    (first / "pack.data").write_text((src / "pack.data").read_text())
    run_lmp(periodic_preamble("pack.data") + "contact_registry record\nrun 0\n"
            + "write_restart rec.restart\n"
            + "contact_registry freeze extents\ncontact_registry write reg.txt\n"
            + "write_restart frozen.restart\n", first)
    want = expected_pairs(x, r, v, {}, L)
    assert read_registry(first / "reg.txt") == want
    for name, cmd in (("rec", "contact_registry freeze extents\n"), ("frozen", "")):
        d = tmp_path / name
        d.mkdir()
        (d / f"{name}.restart").write_bytes((first / f"{name}.restart").read_bytes())
        run_lmp(f"read_restart {name}.restart\nneighbor 1e-3 bin\n" + cmd
                + "contact_registry write reg.txt\n", d, nprocs=2)
        assert (d / "reg.txt").read_text() == (first / "reg.txt").read_text(), name


# ---------------------------------------------------------------------------------------------
# bad input
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("args, words", [
    ("extents extnt 0.1", ["extnt", "constant, extent, velocity or distance"]),
    ("extents constant -1e-4", ["constant", "-1e-4", ">= 0"]),
    ("extents velocity fast", ["velocity", "fast", "not a number"]),
    ("extents extent", ["missing value", "extent"]),
    ("margin 1e-4 extents", ["extents", "exclude"]),
])
def test_bad_keywords(tmp_path, args, words):
    atoms = [(1, 0.0, 0.0, 0.0, R1), (2, 0.02, 0.0, 0.0, R2)]
    proc = run_lmp(header(atoms) + f"contact_registry record\ncontact_registry freeze {args}\n",
                   tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0 and "ERROR" in line, proc.stdout[-1500:]
    for w in words:
        assert w in line, line


def test_extents_without_record(tmp_path):
    atoms = [(1, 0.0, 0.0, 0.0, R1), (2, 0.02, 0.0, 0.0, R2)]
    proc = run_lmp(header(atoms) + "contact_registry freeze extents\n", tmp_path, check=False)
    assert "no recording window" in error_line(proc)


# ---------------------------------------------------------------------------------------------
# the decks: -var registry_rule touched | extents
# ---------------------------------------------------------------------------------------------

def test_deck_rule_in_sample_key(tmp_path):
    """The rule and its tolerances are part of the sample key; today's rule (the default) keeps
    the keys of the samples made before the option existed, and its name ignores the extents'
    tolerances (they are not used)."""
    from tests.decks.test_runs import sample_name
    default = sample_name(tmp_path)
    assert sample_name(tmp_path, registry_rule="touched") == default
    assert sample_name(tmp_path, registry_rule="touched", registry_extent=0.05) == default
    ext = sample_name(tmp_path, registry_rule="extents")
    assert ext != default
    others = {sample_name(tmp_path, registry_rule="extents", **{k: v})
              for k, v in (("registry_extent", 0.05), ("registry_constant", 1e-4),
                           ("registry_velocity", 1e-3), ("registry_distance", 5e-4))}
    assert len(others) == 4 and ext not in others
    # a number's spelling does not matter
    assert sample_name(tmp_path, registry_rule="extents", registry_extent="3.125e-2") == ext


@pytest.mark.parametrize("variables, words", [
    (dict(registry_rule="pfc"), ["registry_rule", "pfc", "touched | extents"]),
    (dict(registry_rule="extents", margin=1e-4), ["margin", "registry_rule touched"]),
    (dict(registry_rule="extents", registry_constant=-1e-4), ["registry_", ">= 0"]),
])
def test_deck_rule_errors(tmp_path, variables, words):
    from tests.helpers.decks_helpers import run_deck
    proc = run_deck("prepare", tmp_path / "runs", check=False, preset="quick", **variables)
    err = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert err, proc.stdout[-1500:]
    for w in words:
        assert w in err[0], err[0]


def test_prepare_with_extents(tmp_path):
    """prepare.in -var registry_rule extents (quick preset, wall cell): the registry saved after
    the relaxation is the box-overlap set of the positions at the freeze, with the tolerances
    given; the key and the summary name the rule."""
    from tests.helpers.decks_helpers import run_deck, summary
    from tests.helpers.lmprun import read_atom_dump
    runs = tmp_path / "runs"
    run_deck("prepare", runs, preset="quick", registry_rule="extents", registry_extent=0.05)
    (key,) = (runs / "samples").glob("quick_*.key")
    listing = key.read_text()
    assert "\nregistry_rule extents\n" in listing and "\nregistry_extent 0.05\n" in listing
    assert summary(key.with_suffix(".json"))["registry_rule"] == "extents"
    (prep,) = (runs / "samples").glob("quick_*_prep")
    run_lmp("read_restart relaxed.restart\n"
            "write_dump all custom atoms.dump id x y z vx vy vz radius modify format float %.17g\n"
            "contact_registry write reg.txt\n", prep, name="in.check")
    [(_, d)] = read_atom_dump(prep / "atoms.dump")
    order = np.argsort(d["id"])
    assert np.array_equal(d["id"][order], np.arange(1, len(order) + 1))
    x = np.stack([d[c][order] for c in ("x", "y", "z")], axis=1)
    v = np.stack([d[c][order] for c in ("vx", "vy", "vz")], axis=1)
    want = expected_pairs(x, d["radius"][order], v, dict(extent=0.05))
    got = read_registry(prep / "reg.txt")
    assert got == want
    assert len(got) > 50


def test_contact_local_with_a_near_coarse_pair_and_no_contact(tmp_path):
    """A registered coarse pair within the fine law's range D0 that does not touch is no
    contact (the coarse law has no attraction): compute contact/local gives no row and no
    crash when it is the only pair in range (the paper preset's relaxed cloud at the first
    compaction trial, seed 12345, overlaps 2000, fraction 0.35: a segfault until the fix)."""
    atoms = [(1, 0.0, 0.0, 0.0, R1), (2, R1 + R2 + 3e-4, 0.0, 0.0, R2)]   # gap 0.3 mm < D0
    script = (header(atoms, box=0.4) + "contact_registry record\n"
              + "contact_registry freeze extents\ncontact_registry write reg.txt\n"
              + "compute cl all contact/local\n"
              + "compute nrow all reduce sum c_cl[5] inputs local\n"
              + "thermo_style custom step c_ph[1] c_ph[2] c_ph[4] c_nrow\n"
              + "run 0\n"
              + 'print "ROWS $(c_ph[1]) $(c_ph[2]) $(c_ph[4]) $(c_nrow)"\n')
    proc = run_lmp(script, tmp_path)
    assert read_registry(tmp_path / "reg.txt") == [(1, 2)]
    m = re.search(r"ROWS (\S+) (\S+) (\S+) (\S+)", proc.stdout)
    assert m, proc.stdout[-2000:]
    # no coarse or fine contact, one registered pair, sum of normal forces over no rows 0
    assert [float(g) for g in m.groups()] == [0.0, 0.0, 1.0, 0.0]
