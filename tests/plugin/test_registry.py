"""Contact registry: which contacts are coarse (docs/model.md §6).

Every expectation is derived from the geometry set up in the input:
- a recorded pair is in the registry iff it touched (g < 0) at a force evaluation while recording
  (contact_registry.md: `record`); `freeze margin M` keeps those with gap <= M at the freeze;
- after the freeze a contact of a registered pair follows the coarse law (phase 1: K_n from the
  coarse E_mod, no attraction), any other contact the fine law (phase 2: fine E_mod, attraction
  F_a = F0 for g <= 0 and F0 (1 - g/D0) for 0 < g < D0, Eqs. 9-10);
- compute contact/phases: [1] touching coarse, [2] touching fine, [3] fine with 0 <= g < D0,
  [4] registry size, [5] recording flag.
Table 2 parameters (pair_coeff * * with no keywords): coarse E_mod 370 MPa, fine E_mod 30 MPa,
F0 = 1.5 N, D0 = 0.5 mm.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from tests.helpers.lmprun import error_line, read_atom_dump, read_local_dump, run_lmp
from tests.helpers.packings import DENSITY, write_data

E_COARSE, E_FINE = 370e6, 30e6
F0, D0 = 1.5, 0.5e-3
RHO = DENSITY     # kg/m3, as the data files of tests/helpers/packings.py
DT = 1e-6
SKIN = 1.0e-3          # > D0 (required) and > the margins used below


def kn(emod, ri, rj):
    """Eq. 2: K_n = E_mod pi r^2 / (R_i + R_j), r = min(R_i, R_j)."""
    r = min(ri, rj)
    return emod * math.pi * r * r / (ri + rj)


def mass(r):
    return RHO * 4.0 / 3.0 * math.pi * r ** 3


def attraction(g):
    """Eqs. 9-10."""
    if g <= 0:
        return F0
    return F0 * (1 - g / D0) if g < D0 else 0.0


def header(atoms, box=0.1, boundary="f f f", extra=""):
    """Input preamble: one type, Table 2 parameters, atoms given as (id, x, y, z, radius)."""
    lines = [
        "units si",
        "atom_style sphere",
        "atom_modify map array",
        f"boundary {boundary}",
        "comm_modify vel yes",
        f"region box block {-box} {box} {-box} {box} {-box} {box}",
        "create_box 1 box",
    ]
    for (i, x, y, z, r) in atoms:
        lines.append(f"create_atoms 1 single {x!r} {y!r} {z!r} units box")
        lines.append(f"set atom {i} diameter {2 * r!r} density {RHO}")
    lines += [
        "pair_style granular/tropdem phase registry",
        "pair_coeff * *",
        f"neighbor {SKIN} bin",
        f"timestep {DT}",
        "fix integ all nve/sphere",
        "compute ph all contact/phases",
        "compute pl all pair/local dist p1 p2 p3 p4 cutoff type",
        "compute pr all property/local patom1 patom2 cutoff type",
        "thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] c_ph[5]",
        "thermo_modify format float %.12g",
        "variable c1 equal c_ph[1]",
        "variable c2 equal c_ph[2]",
        "variable c3 equal c_ph[3]",
        "variable c4 equal c_ph[4]",
        "variable c5 equal c_ph[5]",
        extra,
    ]
    return "\n".join(lines) + "\n"


def stage(name, dump=True):
    """A force evaluation (run 0), the phase counts printed as a STAGE line, optionally the
    pairs (ids, dist, phase, gap, f_n, F_a) dumped to <name>.loc."""
    s = ""
    if dump:
        s += f"dump {name} all local 1 {name}.loc c_pr[1] c_pr[2] c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5]\n"
        s += f"dump_modify {name} format float %.17g\n"
    s += "run 0\n"
    s += f'print "STAGE {name} ${{c1}} ${{c2}} ${{c3}} ${{c4}} ${{c5}}"\n'
    if dump:
        s += f"undump {name}\n"
    return s


def stages(proc):
    out = {}
    for ln in proc.stdout.splitlines():
        if ln.startswith("STAGE "):
            w = ln.split()
            out[w[1]] = tuple(int(round(float(v))) for v in w[2:])
    return out


def pairs_of(path):
    """{(id1, id2): {dist, phase, gap, fn, fa}} of one dump local frame (id1 < id2)."""
    [(_, d)] = read_local_dump(path)
    out = {}
    for k in range(len(d["c_pr[1]"])):
        a, b = int(d["c_pr[1]"][k]), int(d["c_pr[2]"][k])
        out[(min(a, b), max(a, b))] = dict(dist=d["c_pl[1]"][k], phase=int(d["c_pl[2]"][k]),
                                           gap=d["c_pl[3]"][k], fn=d["c_pl[4]"][k],
                                           fa=d["c_pl[5]"][k])
    return out


def place(i, x, y=0.0, z=0.0):
    return f"set atom {i} x {x!r} y {y!r} z {z!r} vx 0 vy 0 vz 0 omega 0 0 0\n"


def log_runs(cwd):
    from lammps.formats import LogFile
    return [{k: np.asarray(v, dtype=float) for k, v in run.items()}
            for run in LogFile(str(Path(cwd) / "log.lammps")).runs]


# ---------------------------------------------------------------------------------------------
# 1. touch, separate, freeze, re-touch -> coarse; never-touched pair -> fine
# ---------------------------------------------------------------------------------------------

R = 5e-3               # all four spheres
G12, G34 = 2.0317e-3, 2.5733e-3   # initial gaps of (1,2), (3,4), chosen so that no step puts
                                   # a gap within round-off of g = 0 or g = D0
V = 1.0                # m/s, each sphere of a pair moves towards the other


def test_touch_separate_retouch_is_coarse_new_pair_is_fine(tmp_path):
    # pair (1,2) on the x axis, pair (3,4) 40 mm away on y = 0.04 (never within range of (1,2))
    atoms = [(1, -R - G12 / 2, 0.0, 0.0, R), (2, R + G12 / 2, 0.0, 0.0, R),
             (3, -R - G34 / 2, 0.04, 0.0, R), (4, R + G34 / 2, 0.04, 0.0, R)]
    gapvars = (
        "variable g12 equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-{r}-{r}\n"
        "variable g34 equal sqrt((x[4]-x[3])^2+(y[4]-y[3])^2+(z[4]-z[3])^2)-{r}-{r}\n"
        "thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] c_ph[5] v_g12 v_g34\n"
        "thermo_modify format float %.12g\n"
        "group a id 1\ngroup b id 2\ngroup c id 3\ngroup d id 4\n").format(r=R)
    n1, n2 = 1500, 1500
    script = header(atoms, extra=gapvars) + f"""
thermo 1
# recording: (1,2) approach head-on at 2 m/s, collide elastically (no dashpot) and fly apart
velocity a set {V} 0 0
velocity b set {-V} 0 0
contact_registry record
run {n1}
contact_registry freeze margin inf
contact_registry write frozen.txt
""" + stage("frozen") + f"""
# after the freeze: both pairs approach at 2 m/s; (1,2) re-touches, (3,4) touches for the first time
velocity a set {V} 0 0
velocity b set {-V} 0 0
velocity c set {V} 0 0
velocity d set {-V} 0 0
thermo 1
run {n2}
""" + place(1, -R - 1e-4) + place(2, R + 1e-4) + place(3, -R - 1e-4, 0.04) + place(4, R + 1e-4, 0.04) \
        + stage("gap") \
        + place(1, -R + 1e-5) + place(2, R - 1e-5) + place(3, -R + 1e-5, 0.04) + place(4, R - 1e-5, 0.04) \
        + stage("overlap")
    proc = run_lmp(script, tmp_path)
    runs = log_runs(tmp_path)
    rec, after = runs[0], runs[2]

    # --- recording window: a touching contact is coarse, nothing is fine; the registry holds
    # (1,2) from the first evaluation with g12 < 0 on.
    g12 = rec["v_g12"]
    # head-on at closing speed 2V: contact at t = G12/(2V) (step 1016), lasting half a
    # period pi sqrt(m_eff/K_n) (~49 steps) -> some steps of the window touch
    t_contact = G12 / (2 * V) / DT
    t_dur = math.pi * math.sqrt(mass(R) / 2 / kn(E_COARSE, R, R)) / DT
    touching = g12 < 0
    assert touching.any(), "pair (1,2) never touched during recording"
    steps = rec["Step"][touching]
    assert abs(steps[0] - t_contact) <= 2 and abs(steps[-1] - (t_contact + t_dur)) <= 3, steps
    np.testing.assert_array_equal(rec["c_ph[1]"], touching.astype(float))
    np.testing.assert_array_equal(rec["c_ph[2]"], 0.0)
    np.testing.assert_array_equal(rec["c_ph[3]"], 0.0)     # no attraction while recording
    np.testing.assert_array_equal(rec["c_ph[5]"], 1.0)
    np.testing.assert_array_equal(rec["c_ph[4]"], np.maximum.accumulate(touching).astype(float))
    assert g12[-1] > D0                                   # separated beyond the range at the freeze

    # --- frozen: (1,2) registered although not in contact; nothing touches
    st = stages(proc)
    assert st["frozen"] == (0, 0, 0, 1, 0)
    lines = (tmp_path / "frozen.txt").read_text().splitlines()
    assert lines[0].startswith("#") and lines[1:] == ["1 2"]

    # --- after the freeze: per step, (1,2) counts as coarse when touching and never as
    # attraction-only; (3,4) counts as fine when touching and as attraction-only for 0 <= g < D0
    g12, g34 = after["v_g12"], after["v_g34"]
    assert (g12 < 0).any() and (g34 < 0).any(), "a pair did not touch after the freeze"
    assert ((g12 >= 0) & (g12 < D0)).any(), "(1,2) never passed through 0 <= g < D0"
    np.testing.assert_array_equal(after["c_ph[1]"], (g12 < 0).astype(float))
    np.testing.assert_array_equal(after["c_ph[2]"], (g34 < 0).astype(float))
    np.testing.assert_array_equal(after["c_ph[3]"], ((g34 >= 0) & (g34 < D0)).astype(float))
    np.testing.assert_array_equal(after["c_ph[4]"], 1.0)
    np.testing.assert_array_equal(after["c_ph[5]"], 0.0)

    # --- both pairs held at g = 0.2 mm (< D0): the coarse pair does not interact (p1 = 0, no
    # attraction), the fine pair feels F0 (1 - g/D0)
    assert st["gap"] == (0, 0, 1, 1, 0)
    p = pairs_of(tmp_path / "gap.loc")
    assert set(p) == {(1, 2), (3, 4)}
    for key in p:
        assert p[key]["dist"] == pytest.approx(2 * R + 2e-4, rel=1e-12)   # rows aligned with ids
    assert p[(1, 2)]["phase"] == 0 and p[(1, 2)]["fa"] == 0.0
    assert p[(3, 4)]["phase"] == 2
    assert p[(3, 4)]["gap"] == pytest.approx(2e-4, rel=1e-9)
    assert p[(3, 4)]["fa"] == pytest.approx(attraction(2e-4), rel=1e-9)     # 0.9 N
    assert p[(3, 4)]["fn"] == 0.0

    # --- both pairs overlapping by 20 um: coarse law (coarse K_n, no F_a) for (1,2), fine law
    # (fine K_n, F_a = F0) for (3,4)
    assert st["overlap"] == (1, 1, 0, 1, 0)
    p = pairs_of(tmp_path / "overlap.loc")
    assert p[(1, 2)]["phase"] == 1 and p[(3, 4)]["phase"] == 2
    assert p[(1, 2)]["gap"] == pytest.approx(-2e-5, rel=1e-6)
    assert p[(1, 2)]["fn"] == pytest.approx(kn(E_COARSE, R, R) * 2e-5, rel=1e-6)
    assert p[(1, 2)]["fa"] == 0.0
    assert p[(3, 4)]["fn"] == pytest.approx(kn(E_FINE, R, R) * 2e-5, rel=1e-6)
    assert p[(3, 4)]["fa"] == pytest.approx(F0, rel=1e-12)


# ---------------------------------------------------------------------------------------------
# 2. freeze margin
# ---------------------------------------------------------------------------------------------

# four pairs (i, j, R_i, R_j) on lines 30 mm apart (no contact between lines); A, B, C touch
# while recording, D never does
PAIRS = {"A": (1, 2, 5e-3, 3e-3), "B": (3, 4, 4e-3, 4e-3), "C": (5, 6, 2e-3, 5e-3),
         "D": (7, 8, 3e-3, 3e-3)}
LINE_Y = {"A": 0.0, "B": 0.03, "C": 0.06, "D": 0.09}


def pair_atoms(gaps):
    atoms = []
    for name, (i, j, ri, rj) in PAIRS.items():
        h = (ri + rj + gaps[name]) / 2
        atoms += [(i, -h, LINE_Y[name], 0.0, ri), (j, h, LINE_Y[name], 0.0, rj)]
    return atoms


def place_pairs(gaps):
    s = ""
    for (i, x, y, z, r) in pair_atoms(gaps):
        s += place(i, x, y, z)
    return s


@pytest.mark.parametrize("margin, gaps_at_freeze", [
    (3e-4, {"A": 1e-4, "B": 4e-4, "C": 3e-3}),       # A kept; B (fine: attraction-only) dropped
    (0.0, {"A": -1e-5, "B": 1e-6, "C": 3e-3}),       # only the pair still touching is kept
    (9e-4, {"A": 1e-4, "B": 4e-4, "C": 9.5e-4}),     # margin just below the skin: A, B kept
    (math.inf, {"A": 1e-4, "B": 4e-4, "C": 3e-3}),   # every pair that ever touched
])
def test_freeze_margin(tmp_path, margin, gaps_at_freeze):
    # one rank, non-periodic box: every partner is an owned atom, so the gaps at the freeze are
    # those set just before it (see test_freeze_margin_uses_current_positions for ghosts)
    touch = -1e-5
    gaps = dict(A=touch, B=touch, C=touch, D=3e-3)
    frz = dict(gaps_at_freeze, D=3e-3)
    mtxt = "inf" if math.isinf(margin) else repr(margin)
    script = (header(pair_atoms(gaps)) + "contact_registry record\n" + stage("rec", dump=False)
              + place_pairs(frz) + f"contact_registry freeze margin {mtxt}\n" + stage("frozen")
              + place_pairs(dict(A=touch, B=touch, C=touch, D=touch)) + stage("touch"))
    proc = run_lmp(script, tmp_path)
    st = stages(proc)
    names = {(PAIRS[n][0], PAIRS[n][1]): n for n in PAIRS}

    # recording: A, B, C touch -> registered and coarse
    assert st["rec"] == (3, 0, 0, 3, 1)
    # kept = recorded pairs with gap <= margin at the freeze
    kept = {n for n in "ABC" if frz[n] <= margin}
    m = re.search(r"frozen with margin \S+: (\d+) coarse pairs registered, (\d+) dropped", proc.stdout)
    assert m and (int(m[1]), int(m[2])) == (len(kept), 3 - len(kept)), m
    # after the freeze: touching kept pairs are coarse, touching others fine; non-kept pairs
    # with 0 <= g < D0 are attraction-only (fine), kept ones at such gaps do not interact
    c1 = sum(1 for n in kept if frz[n] < 0)
    c2 = sum(1 for n in "ABCD" if n not in kept and frz[n] < 0)
    c3 = sum(1 for n in "ABCD" if n not in kept and 0 <= frz[n] < D0)
    assert st["frozen"] == (c1, c2, c3, len(kept), 0)
    p = pairs_of(tmp_path / "frozen.loc")
    for key, n in names.items():
        g = frz[n]
        if g >= D0:
            continue
        want = 1 if (n in kept and g < 0) else 0 if n in kept else 2
        assert p[key]["phase"] == want, (n, p[key])
        assert p[key]["fa"] == pytest.approx(0.0 if n in kept else attraction(g), abs=1e-12)
    # all four pairs touching: the kept ones coarse, the others (incl. D, never touched) fine
    assert st["touch"] == (len(kept), 4 - len(kept), 0, len(kept), 0)
    p = pairs_of(tmp_path / "touch.loc")
    for key, n in names.items():
        i, j, ri, rj = PAIRS[n]
        coarse = n in kept
        assert p[key]["phase"] == (1 if coarse else 2), (n, p[key])
        assert p[key]["fn"] == pytest.approx(kn(E_COARSE if coarse else E_FINE, ri, rj) * 1e-5,
                                             rel=1e-6)
        assert p[key]["fa"] == (0.0 if coarse else F0)


@pytest.mark.parametrize("margin", [SKIN, 2 * SKIN])
def test_freeze_margin_not_below_skin_is_an_error(tmp_path, margin):
    gaps = dict(A=-1e-5, B=-1e-5, C=-1e-5, D=3e-3)
    script = (header(pair_atoms(gaps)) + "contact_registry record\nrun 0\n"
              + f"contact_registry freeze margin {margin!r}\n")
    proc = run_lmp(script, tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0 and line.startswith("ERROR"), proc.stdout[-2000:]
    assert "margin" in line and "skin" in line, line
    assert f"{margin:g}" in line, line           # it names the value given


# ---------------------------------------------------------------------------------------------
# 3. file round trip
# ---------------------------------------------------------------------------------------------

# 1 - 6 - 7 a chain on y = 0, 2 - 5 on y = 0.03, 3 - 4 on y = 0.06, all overlapping by 20 um;
# atom 8 alone: the touching pairs, id1 < id2, sorted: (1,6) (2,5) (3,4) (6,7)
RT_ATOMS = [(1, -0.00998, 0.0, 0.0, R), (6, 0.0, 0.0, 0.0, R), (7, 0.00998, 0.0, 0.0, R),
            (2, -0.00499, 0.03, 0.0, R), (5, 0.00499, 0.03, 0.0, R),
            (3, -0.00499, 0.06, 0.0, R), (4, 0.00499, 0.06, 0.0, R),
            (8, 0.0, 0.09, 0.0, R)]


def touching_pairs(atoms):
    out = []
    for a in range(len(atoms)):
        for b in range(a + 1, len(atoms)):
            (i, *xi, ri), (j, *xj, rj) = atoms[a], atoms[b]
            if math.dist(xi, xj) - ri - rj < 0:
                out.append((min(i, j), max(i, j)))
    return sorted(out)


def test_file_round_trip(tmp_path):
    # create the atoms in id order (create_atoms numbers them 1, 2, ...)
    atoms = sorted(RT_ATOMS)
    expect = touching_pairs(atoms)
    assert expect == [(1, 6), (2, 5), (3, 4), (6, 7)]
    n = len(expect)
    (tmp_path / "extra.txt").write_text("# a hand-written registry\n\n4 5   # comment\n")
    script = (header(atoms) + "contact_registry record\n" + stage("rec", dump=False)
              + "contact_registry freeze\n" + stage("frozen")
              + "contact_registry write reg.txt\n"
              + "contact_registry clear\n" + stage("cleared")
              + "contact_registry read reg.txt\n" + stage("read")
              + "contact_registry read reg.txt append\n" + stage("append", dump=False)
              + "contact_registry read extra.txt append\n" + stage("extra", dump=False)
              + "contact_registry write reg2.txt\n"
              + "contact_registry read reg.txt\n" + stage("replaced", dump=False)
              + "contact_registry write reg3.txt\n")
    proc = run_lmp(script, tmp_path)
    st = stages(proc)

    text = (tmp_path / "reg.txt").read_text()
    lines = text.splitlines()
    assert lines[0].startswith("#")
    assert [ln for ln in lines[1:]] == [f"{a} {b}" for a, b in expect]

    assert st["frozen"] == (n, 0, 0, n, 0)
    assert st["cleared"] == (0, n, 0, 0, 0)      # same contacts, now all fine
    assert st["read"] == (n, 0, 0, n, 0)         # restored
    assert st["append"] == (n, 0, 0, n, 0)       # appending the same pairs adds nothing
    assert st["extra"] == (n, 0, 0, n + 1, 0)    # (4,5) is new (not touching: phases unchanged)
    assert st["replaced"] == (n, 0, 0, n, 0)     # read without append replaces
    for name in ("frozen", "read"):
        p = pairs_of(tmp_path / f"{name}.loc")
        assert {k: v["phase"] for k, v in p.items() if v["phase"]} == {k: 1 for k in expect}
    p = pairs_of(tmp_path / "cleared.loc")
    assert {k: v["phase"] for k, v in p.items() if v["phase"]} == {k: 2 for k in expect}

    lines2 = (tmp_path / "reg2.txt").read_text().splitlines()
    assert lines2[1:] == [f"{a} {b}" for a, b in sorted(expect + [(4, 5)])]
    assert (tmp_path / "reg3.txt").read_text() == text


# ---------------------------------------------------------------------------------------------
# 4. restart files keep the registry and the recording state
# ---------------------------------------------------------------------------------------------

def restart_preamble(fname):
    """A fresh input: the plugin auto-loads; style, coeffs, comm and map come from the file."""
    return f"""
read_restart {fname}
neighbor {SKIN} bin
fix integ all nve/sphere
compute ph all contact/phases
compute pl all pair/local dist p1 p2 p3 p4 cutoff type
compute pr all property/local patom1 patom2 cutoff type
thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] c_ph[5]
variable c1 equal c_ph[1]
variable c2 equal c_ph[2]
variable c3 equal c_ph[3]
variable c4 equal c_ph[4]
variable c5 equal c_ph[5]
"""


@pytest.mark.slow
def test_registry_survives_restart(tmp_path):
    # (1,2) touch while recording, (3,4) 3 mm apart; same lines as the margin test
    touch = -1e-5
    atoms = pair_atoms(dict(A=touch, B=3e-3, C=5e-2, D=5e-2))[:4]
    sep = dict(A=3e-3, B=3e-3, C=5e-2, D=5e-2)
    both = dict(A=touch, B=touch, C=5e-2, D=5e-2)
    first = (header(atoms) + "contact_registry record\n" + stage("rec", dump=False)
             + "write_restart rec.restart\n"
             + "".join(place(*a[:4]) for a in pair_atoms(sep)[:4])
             + "contact_registry freeze\n" + stage("frozen", dump=False)
             + "contact_registry write before.txt\n"
             + "write_restart frozen.restart\n")
    st = stages(run_lmp(first, tmp_path / "first"))
    assert st["rec"] == (1, 0, 0, 1, 1)
    assert st["frozen"] == (0, 0, 0, 1, 0)

    # frozen restart: registry size 1, not recording; (1,2) re-touches -> coarse, (3,4) -> fine
    d = tmp_path / "frozen"
    d.mkdir()
    (d / "frozen.restart").write_bytes((tmp_path / "first" / "frozen.restart").read_bytes())
    script = (restart_preamble("frozen.restart") + stage("after", dump=False)
              + "contact_registry write after.txt\n"
              + "".join(place(*a[:4]) for a in pair_atoms(both)[:4]) + stage("touch"))
    st = stages(run_lmp(script, d))
    assert st["after"] == (0, 0, 0, 1, 0)
    assert (d / "after.txt").read_text() == (tmp_path / "first" / "before.txt").read_text()
    assert st["touch"] == (1, 1, 0, 1, 0)
    p = pairs_of(d / "touch.loc")
    assert p[(1, 2)]["phase"] == 1 and p[(3, 4)]["phase"] == 2
    assert p[(1, 2)]["fn"] == pytest.approx(kn(E_COARSE, 5e-3, 3e-3) * 1e-5, rel=1e-6)
    assert p[(3, 4)]["fn"] == pytest.approx(kn(E_FINE, 4e-3, 4e-3) * 1e-5, rel=1e-6)

    # restart written while recording: still recording after read_restart (so freeze is legal,
    # and a pair touching now is coarse and gets registered)
    d = tmp_path / "recording"
    d.mkdir()
    (d / "rec.restart").write_bytes((tmp_path / "first" / "rec.restart").read_bytes())
    script = (restart_preamble("rec.restart") + stage("after", dump=False)
              + "".join(place(*a[:4]) for a in pair_atoms(both)[:4]) + stage("touch")
              + "contact_registry freeze\n" + stage("frozen", dump=False))
    st = stages(run_lmp(script, d))
    assert st["after"] == (1, 0, 0, 1, 1)
    assert st["touch"] == (2, 0, 0, 2, 1)
    p = pairs_of(d / "touch.loc")
    assert p[(1, 2)]["phase"] == 1 and p[(3, 4)]["phase"] == 1
    assert st["frozen"] == (2, 0, 0, 2, 0)


# ---------------------------------------------------------------------------------------------
# 5. a periodic packing on 1 and 4 MPI ranks
# ---------------------------------------------------------------------------------------------

def make_packing(seed=2023, n=7, a=9.5e-3, disp=1.4e-3, max_overlap=5e-5, vsd=1.0):
    """n^3 spheres on a cubic lattice (spacing a) with random displacements, radii 2-5 mm, in a
    periodic cube; radii of pairs overlapping by more than max_overlap are reduced (not below
    2 mm: the closest centres are a - 2 sqrt(3) disp > 4 mm apart, so this always succeeds).
    Random velocities (sd vsd per component) make pairs collide while recording."""
    rng = np.random.default_rng(seed)
    L = n * a
    g = (np.arange(n) + 0.5) * a
    x = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    x = x + rng.uniform(-disp, disp, x.shape)
    r = rng.uniform(2e-3, 5e-3, len(x))
    for _ in range(100):
        ov = -gaps(x, r, L)
        bad = np.argwhere(np.triu(ov > max_overlap, 1))
        if len(bad) == 0:
            break
        for i, j in bad:
            ex = (ov[i, j] - max_overlap) / 2 * (1 + 1e-6)
            r[i], r[j] = max(r[i] - ex, 2e-3), max(r[j] - ex, 2e-3)
    else:
        raise RuntimeError("packing generator did not converge")
    v = rng.normal(0.0, vsd, x.shape)
    return x, r, v, L


def gaps(x, r, L):
    """Matrix of gaps g_ij = |x_j - x_i| - R_i - R_j under minimum image (diagonal +inf)."""
    d = x[None, :, :] - x[:, None, :]
    d -= L * np.round(d / L)
    g = np.sqrt((d ** 2).sum(-1)) - r[:, None] - r[None, :]
    np.fill_diagonal(g, np.inf)
    return g


# the mixture's laws, NVE and the contact counts of compute contact/phases in thermo
PHASE_LAWS = f"""pair_style granular/tropdem phase registry
pair_coeff * *
neighbor {SKIN} bin
timestep {DT}
fix integ all nve/sphere
compute ph all contact/phases
thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] c_ph[5]"""


def periodic_preamble(data):
    return f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
read_data {data}
{PHASE_LAWS}
thermo_modify format float %.12g
variable c1 equal c_ph[1]
variable c2 equal c_ph[2]
variable c3 equal c_ph[3]
variable c4 equal c_ph[4]
variable c5 equal c_ph[5]
"""


def read_registry(path):
    lines = Path(path).read_text().splitlines()
    assert lines[0].startswith("#"), lines[:1]
    pairs = [tuple(int(w) for w in ln.split()) for ln in lines[1:]]
    assert all(a < b for a, b in pairs) and pairs == sorted(pairs) and len(set(pairs)) == len(pairs)
    return pairs


def atoms_frame(path):
    [(_, d)] = read_atom_dump(path)
    cols = ("xu", "yu", "zu") if "xu" in d else ("x", "y", "z")
    return d["id"].astype(int), np.stack([d[c] for c in cols], axis=1), d


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    d = tmp_path_factory.mktemp("packing")
    x, r, v, L = make_packing()
    write_data(d / "pack.data", x, r, np.ones(len(x), dtype=int), (L, L, L), vel=v)
    return d, x, r, v, L


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 4])
def test_packing_record_is_the_set_of_touching_pairs(tmp_path, packing, nprocs):
    """record + one force evaluation (run 0, no motion) registers exactly the pairs that overlap
    in the data file (computed here under minimum image): the same file on 1 and 4 ranks."""
    src, x, r, v, L = packing
    (tmp_path / "pack.data").write_text((src / "pack.data").read_text())
    g = gaps(x, r, L)
    expect = sorted((i + 1, j + 1) for i, j in np.argwhere(np.triu(g < 0, 1)))
    assert len(expect) >= 10     # the generator yields a couple of dozen overlapping pairs
    # some of them only overlap through a periodic boundary (ghost images)
    assert any(np.any(np.abs(x[i - 1] - x[j - 1]) > L / 2) for i, j in expect)
    script = (periodic_preamble("pack.data") + "contact_registry record\n"
              + stage("rec", dump=False) + "contact_registry freeze\n"
              + "contact_registry write reg.txt\n")
    st = stages(run_lmp(script, tmp_path, nprocs=nprocs))
    assert st["rec"] == (len(expect), 0, 0, len(expect), 1)
    assert read_registry(tmp_path / "reg.txt") == expect
    text = (tmp_path / "reg.txt").read_text()
    assert text.splitlines()[1:] == [f"{a} {b}" for a, b in expect]


@pytest.mark.slow
@pytest.mark.parametrize("nprocs", [1, 4])
def test_packing_freeze_margin_across_images_and_ranks(tmp_path, packing, nprocs):
    """Relax while recording, then freeze with a margin: the registry keeps exactly the pairs
    of the ever-touched set whose gap (minimum image, from the positions at the freeze) is <= M.
    Partners across a periodic boundary or on another rank are found as ghosts."""
    src, x, r, v, L = packing
    (tmp_path / "pack.data").write_text((src / "pack.data").read_text())
    margin = 4e-4
    script = (periodic_preamble("pack.data") + "fix visc all viscous 0.02\n"
              + "contact_registry record\nrun 300\n"
              + "contact_registry write ever.txt\n"
              + "write_dump all custom freeze.dump id x y z modify format float %.17g\n"
              + f"contact_registry freeze margin {margin!r}\n"
              + "contact_registry write kept.txt\n" + stage("frozen", dump=False))
    st = stages(run_lmp(script, tmp_path, nprocs=nprocs))
    ever = read_registry(tmp_path / "ever.txt")
    kept = read_registry(tmp_path / "kept.txt")
    ids, xf, _ = atoms_frame(tmp_path / "freeze.dump")
    pos = np.empty_like(xf)
    pos[ids - 1] = xf
    g = gaps(pos, r, L)
    # every pair that overlaps in the data file touched at step 0
    initial = {(i + 1, j + 1) for i, j in np.argwhere(np.triu(gaps(x, r, L) < 0, 1))}
    assert initial <= set(ever)
    expect = [p for p in ever if g[p[0] - 1, p[1] - 1] <= margin]
    assert kept == expect
    assert 0 < len(kept) < len(ever)       # the margin both keeps and drops pairs here
    # some kept pairs are close only through a periodic boundary (wrapped positions)
    assert any(np.any(np.abs(pos[i - 1] - pos[j - 1]) > L / 2) for i, j in kept)
    assert st["frozen"][3] == len(kept) and st["frozen"][4] == 0


@pytest.fixture(scope="module")
def relaxed(packing):
    """The packing relaxed for 300 steps while recording (1 rank) and frozen (margin inf): the
    registry file it writes."""
    d, x, r, v, L = packing
    script = (periodic_preamble("pack.data") + "fix visc all viscous 0.02\n"
              + "contact_registry record\nrun 300\ncontact_registry freeze\n"
              + "contact_registry write reg.txt\n")
    run_lmp(script, d, name="in.relax")
    return d, x, r, L


DRIFT = (20.0, 15.0, 10.0)     # m/s, added to every atom: rebuilds and migrations
NSTEP, NOUT = 400, 20


@pytest.mark.slow
def test_registry_read_survives_migration_on_4_ranks(tmp_path, relaxed):
    """The recorded registry is read from its file into the initial packing (whose overlapping
    pairs it contains, so there are coarse and fine contacts from step 0) and carried through a
    run with a drift on 1 and 4 ranks: it is written back unchanged, and the phase counts agree
    (between the runs, and with the geometry) at every output step."""
    src, x0, r, L = relaxed
    reg_in = (src / "reg.txt").read_text()
    registry = read_registry(src / "reg.txt")
    n_reg = len(registry)
    g0 = gaps(x0, r, L)
    assert {(i + 1, j + 1) for i, j in np.argwhere(np.triu(g0 < 0, 1))} <= set(registry)
    results = {}
    for nprocs in (1, 4):
        d = tmp_path / f"np{nprocs}"
        d.mkdir()
        (d / "pack.data").write_text((src / "pack.data").read_text())
        (d / "reg.txt").write_text(reg_in)
        script = (periodic_preamble("pack.data")
                  + "contact_registry read reg.txt\n"
                  + f"velocity all set {DRIFT[0]} {DRIFT[1]} {DRIFT[2]} sum yes\n"
                  + f"dump dp all custom {NSTEP} procs.dump id proc\n"
                  + f"dump dx all custom {NOUT} pos.dump id xu yu zu\n"
                  + "dump_modify dx format float %.17g\n"
                  + f"thermo {NOUT}\nrun {NSTEP}\nundump dp\nundump dx\n"
                  + "contact_registry write out.txt\n")
        proc = run_lmp(script, d, nprocs=nprocs)
        builds = int(re.search(r"Neighbor list builds = (\d+)", proc.stdout)[1])
        grid = tuple(int(k) for k in re.search(r"(\d+) by (\d+) by (\d+) MPI processor grid",
                                               proc.stdout).groups())
        frames = []
        for _, f in read_atom_dump(d / "pos.dump"):
            pos = np.empty((len(f["id"]), 3))
            pos[f["id"].astype(int) - 1] = np.stack([f["xu"], f["yu"], f["zu"]], axis=1)
            frames.append(pos)
        th = log_runs(d)[-1]
        counts = np.stack([th[f"c_ph[{k}]"] for k in range(1, 6)], axis=1).astype(int)
        results[nprocs] = dict(counts=counts, builds=builds, grid=grid, frames=frames, dir=d)

        # the registry that was read, carried through the run, is written back unchanged
        assert (d / "out.txt").read_text() == reg_in, f"{nprocs} ranks: registry changed"
        np.testing.assert_array_equal(counts[:, 3], n_reg)
        np.testing.assert_array_equal(counts[:, 4], 0)

    # many rebuilds: the contact memory rebuilds once two atoms may have closed skin - D0, i.e.
    # every (SKIN - D0) / (2 |drift|) ~ 9 steps at a drift of 27 m/s (plus relative motion)
    vmax = math.sqrt(sum(c * c for c in DRIFT))
    expect_builds = NSTEP / ((SKIN - D0) / (2 * vmax) / DT)
    for nprocs, res in results.items():
        assert res["builds"] >= 0.8 * expect_builds, (nprocs, res["builds"], expect_builds)

    # migrations on 4 ranks: in a direction split into P subdomains of width L/P, a uniform
    # drift moving an atom by s crosses a subdomain boundary for a fraction min(1, P s / L)
    [(_, f0), (_, f1)] = read_atom_dump(results[4]["dir"] / "procs.dump")
    moved = np.mean(f0["proc"] != f1["proc"])
    est = max(min(1.0, p * DRIFT[k] * NSTEP * DT / L) for k, p in enumerate(results[4]["grid"])
              if p > 1)
    assert moved >= 0.5 * est, (moved, est, results[4]["grid"])

    # phase counts, 1 vs 4 ranks, at every output step. The two trajectories differ only by
    # round-off (different summation order of the forces), so a count can differ only through a
    # pair whose gap lies within 2 max|dx| (dx = position difference between the two runs) of a
    # threshold: g = 0 (touching or not) for registered and unregistered pairs, g = D0 for the
    # attraction-only count. The tolerance of each count is the number of such pairs (usually
    # 0: the counts must then agree exactly). max|dx| itself must stay at round-off level
    # (1e-9 m << D0): lost or mis-signed contact histories would change forces by O(mu f_n)
    # and the positions by micrometres within these steps. The counts of the 1-rank run must
    # also be those of the geometry (registered & g < 0; unregistered & g < 0; unregistered &
    # 0 <= g < D0), within the same tolerance.
    reg = np.zeros_like(g0, dtype=bool)
    for a, b in registry:
        reg[a - 1, b - 1] = reg[b - 1, a - 1] = True
    up = np.triu(np.ones_like(reg), 1)
    c1s, c4s = results[1]["counts"], results[4]["counts"]
    assert len(c1s) == len(c4s) == len(results[1]["frames"]) == NSTEP // NOUT + 1
    maxdx = 0.0
    for row, (p1, p4) in enumerate(zip(results[1]["frames"], results[4]["frames"])):
        dx = np.abs(p1 - p4)
        dx = np.minimum(dx, L - dx).max()
        maxdx = max(maxdx, dx)
        assert dx < 1e-9, f"step {row * NOUT}: 1- and 4-rank trajectories differ by {dx} m"
        eps = 2 * dx + 1e-15
        g = gaps(p1, r, L)
        near0 = up & (np.abs(g) <= eps)
        nearD = up & (np.abs(g - D0) <= eps)
        tol = (np.sum(near0 & reg), np.sum(near0 & ~reg), np.sum((near0 | nearD) & ~reg))
        geo = (np.sum(up & reg & (g < 0)), np.sum(up & ~reg & (g < 0)),
               np.sum(up & ~reg & (g >= 0) & (g < D0)))
        for k in range(3):
            assert abs(c1s[row, k] - geo[k]) <= tol[k], (row * NOUT, k + 1, c1s[row], geo, tol)
            assert abs(c4s[row, k] - c1s[row, k]) <= tol[k], (row * NOUT, k + 1, c1s[row], c4s[row], tol)
    # the comparison covers coarse, fine and attraction-only contacts
    assert c1s[:, 0].sum() > 0 and c1s[:, 1].sum() > 0 and c1s[:, 2].sum() > 0, c1s
    print("builds", {k: v["builds"] for k, v in results.items()}, "expected", expect_builds,
          "moved", moved, "est", est, "max dx", maxdx, "counts\n", c1s)


@pytest.mark.slow
def test_registry_restart_across_rank_counts(tmp_path, relaxed):
    """A restart file written on 4 ranks (after a run with migrations) holds the registry: read
    back on 1 and on 4 ranks it writes the same file as the one read in the first place."""
    src, x0, r, L = relaxed
    reg_in = (src / "reg.txt").read_text()
    n_reg = len(read_registry(src / "reg.txt"))
    d = tmp_path / "write"
    d.mkdir()
    (d / "pack.data").write_text((src / "pack.data").read_text())
    (d / "reg.txt").write_text(reg_in)
    run_lmp(periodic_preamble("pack.data") + "contact_registry read reg.txt\n"
            + f"velocity all set {DRIFT[0]} {DRIFT[1]} {DRIFT[2]} sum yes\n"
            + "run 100\nwrite_restart r.restart\n", d, nprocs=4)
    for nprocs in (1, 4):
        e = tmp_path / f"read{nprocs}"
        e.mkdir()
        (e / "r.restart").write_bytes((d / "r.restart").read_bytes())
        script = (f"read_restart r.restart\nneighbor {SKIN} bin\n"
                  + "contact_registry write direct.txt\n"
                  + "fix integ all nve/sphere\ncompute ph all contact/phases\n"
                  + "thermo_style custom step c_ph[1] c_ph[2] c_ph[3] c_ph[4] c_ph[5]\n"
                  + "".join(f"variable c{k} equal c_ph[{k}]\n" for k in range(1, 6))
                  + stage("after", dump=False) + "contact_registry write after.txt\n")
        st = stages(run_lmp(script, e, nprocs=nprocs))
        assert (e / "direct.txt").read_text() == reg_in, nprocs
        assert (e / "after.txt").read_text() == reg_in, nprocs
        assert st["after"][3] == n_reg and st["after"][4] == 0


# ---------------------------------------------------------------------------------------------
# 6. the freeze uses the current positions, whatever happened since the last run
# ---------------------------------------------------------------------------------------------

# Periodic cube of 50 mm; spheres 1 and 2 (R = 5 mm) touch through the x boundary only: their
# centres are 40.01 mm apart in the box, 9.99 mm through the image (overlap 10 um). So the
# partner is found as a ghost image even on one rank.
PBOX = 0.05
X1, X2 = 0.004995, 0.045005


def periodic_pair_input():
    return f"""
units si
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 {PBOX} 0 {PBOX} 0 {PBOX}
create_box 1 box
create_atoms 1 single {X1} 0.025 0.025 units box
create_atoms 1 single {X2} 0.025 0.025 units box
set group all diameter {2 * R} density {RHO}
{PHASE_LAWS}
group two id 2
contact_registry record
run 0
"""


MARGIN = 3e-4


@pytest.mark.parametrize("how, gap", [
    ("run", 1e-4),               # control: displace, run 0 (ghosts refreshed), freeze
    ("displace_atoms", 1e-4),    # freeze right after displace_atoms
    ("set", 5e-4),               # freeze right after set x
    pytest.param("restart", -1e-5, marks=pytest.mark.slow),   # read_restart, then freeze
])
def test_freeze_margin_uses_current_positions(tmp_path, how, gap):
    """contact_registry.md: `freeze margin M` keeps the pairs whose *current* gap is <= M. The
    expectation is gap <= M, from where the atoms are when freeze is executed."""
    g0 = (PBOX - (X2 - X1)) - 2 * R
    assert g0 == pytest.approx(-1e-5, rel=1e-6)          # touching through the image
    # moving atom 2 towards -x takes it away from atom 1's periodic image at X1 + PBOX
    shift = -(gap - g0)
    script = periodic_pair_input()
    if how == "run":
        script += f"displace_atoms two move {shift!r} 0 0 units box\nrun 0\n"
    elif how == "displace_atoms":
        script += f"displace_atoms two move {shift!r} 0 0 units box\n"
    elif how == "set":
        script += f"set atom 2 x {X2 + shift!r}\n"
    elif how == "restart":
        run_lmp(script + "write_restart rec.restart\n", tmp_path / "first")
        (tmp_path / "rec.restart").write_bytes((tmp_path / "first" / "rec.restart").read_bytes())
        script = f"read_restart rec.restart\nneighbor {SKIN} bin\n"
    script += f"contact_registry freeze margin {MARGIN!r}\ncontact_registry write reg.txt\n"
    proc = run_lmp(script, tmp_path)
    want = [(1, 2)] if gap <= MARGIN else []
    got = read_registry(tmp_path / "reg.txt")
    assert got == want, (f"after {how}: gap {gap:g} m, margin {MARGIN:g} m -> expected "
                         f"{want}, registry {got}")


def test_write_after_delete_atoms_reads_back(tmp_path):
    """contact_registry write then read must round-trip: a pair whose atom was deleted can no
    longer be a contact, so it must not be written (`read` rejects unknown atom IDs), and the
    size reported must match the pairs written."""
    # chain 1 - 2 - 3 touching (overlap 20 um), 4 alone
    atoms = [(1, -0.00998, 0.0, 0.0, R), (2, 0.0, 0.0, 0.0, R), (3, 0.00998, 0.0, 0.0, R),
             (4, 0.0, 0.05, 0.0, R)]
    script = (header(atoms) + "contact_registry record\nrun 0\ncontact_registry freeze\n"
              + "group g3 id 3\ndelete_atoms group g3 compress no\n"
              + "contact_registry write reg.txt\n" + stage("deleted", dump=False)
              + "contact_registry read reg.txt\n" + stage("reread", dump=False))
    proc = run_lmp(script, tmp_path, check=False)
    text = (tmp_path / "reg.txt").read_text() if (tmp_path / "reg.txt").exists() else ""
    assert proc.returncode == 0, f"{error_line(proc)}\nwritten file:\n{text}"
    assert read_registry(tmp_path / "reg.txt") == [(1, 2)]
    st = stages(proc)
    assert st["deleted"][3] == 1 and st["reread"][3] == 1
