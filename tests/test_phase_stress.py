"""Which phase carries the stress: the partial Love–Weber stresses of compute contact/phases
(values 18–27: pc qc pf qf pw qw spc sqc spf sqf) and of tropdem-post (tables.contact_row:
lw_p_coarse …, share_*), on a hand-built packing whose partial stresses are known in closed
form.

Twelve spheres in a periodic cube (side 2L), at rest, evaluated once (run 0): no tangential
spring, no dashpot, so each contact's force on particle 1 is (K_n δ − F_a) n, n = d/|d|,
d = x1 − x2, K_n = E_mod π r²/(R1 + R2) (Eq. 2), F_a the fine attraction (Eqs. 9–10: F0 when
touching, F0 (1 − g/D0) for 0 < g < D0; none for coarse contacts). Its Love–Weber term is
(K_n δ − F_a) |d| n ⊗ n. Three coarse pairs (registered: they touch while the registry records)
— along z, along z across the periodic boundary (a ghost pair), along (1, 0, 1)/√2 — and three
fine ones placed after the freeze — along x (touching), along y (attraction only) and along
(0, 1, 1)/√2. σ_ab = (1/V) Σ of these terms, V = (2L)³; p = tr σ/3, q = σzz − (σxx + σyy)/2
(the cells' q). Two of the pairs straddle x = 0, the boundary of the two ranks'
sub-domains (`processors 2 1 1`), so the 2-rank run counts ghost pairs once.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from lmprun import run_lmp, thermo_table
from layouts import ROOT, deck_string, phase_values

import tropdem_post as tp
from tropdem_post.stress import Q_SHARE_MIN, phase_shares
from tropdem_post.tables import contact_row

E_COARSE, E_FINE = 370e6, 30e6     # Table 2 (pair_coeff * * without keywords)
F0, D0 = 1.5, 0.5e-3
RHO = 2710.0
L = 0.01                           # box [-L, L]^3
V = (2 * L) ** 3
R = 1e-3
S = 6e-3                           # cluster offsets
NAMES = [v.name for v in phase_values()]
FIRST = NAMES.index("pc") + 1      # c_ph index of pc
VALUES = NAMES[FIRST - 1:]         # pc qc pf qf pw qw spc sqc spf sqf


def kn(emod, r1, r2):
    return emod * math.pi * min(r1, r2) ** 2 / (r1 + r2)


def unit(*v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


# (atom 1, atom 2, radius 1, radius 2, phase, centre, direction, gap (negative = overlap));
# atom 1 sits at centre + (|d|/2) n, atom 2 at centre − (|d|/2) n
PAIRS = [
    (1, 2, R, R, "coarse", (-S, -S, 0.0), unit(0, 0, 1), -2e-5),
    (3, 4, 1.5e-3, R, "coarse", (S, -S, L), unit(0, 0, 1), -3e-5),    # across z = ±L
    (5, 6, R, R, "coarse", (0.0, 0.0, 0.0), unit(1, 0, 1), -1e-5),     # straddles x = 0
    (7, 8, R, R, "fine", (0.0, S, -S), unit(1, 0, 0), -3e-4),          # straddles x = 0
    (9, 10, R, R, "fine", (-S, S, S), unit(0, 1, 0), 2e-4),            # attraction only
    (11, 12, R, 1.2e-3, "fine", (S, S, S), unit(0, 1, 1), -2e-4),
]


def closed_form():
    """σ per phase (3×3, Pa) and the resulting p, q, shares, from the formulas above."""
    sig = {"coarse": np.zeros((3, 3)), "fine": np.zeros((3, 3))}
    for _, _, r1, r2, phase, _, n, g in PAIRS:
        dist = r1 + r2 + g
        if phase == "coarse":
            f = kn(E_COARSE, r1, r2) * max(-g, 0.0)
        else:
            fa = F0 if g <= 0 else F0 * (1 - g / D0)
            f = kn(E_FINE, r1, r2) * max(-g, 0.0) - fa
        sig[phase] += f * dist * np.outer(n, n) / V
    out = {}
    for phase, key in (("coarse", "c"), ("fine", "f")):
        s = sig[phase]
        out["p" + key] = np.trace(s) / 3
        out["q" + key] = s[2, 2] - 0.5 * (s[0, 0] + s[1, 1])
    out["pw"] = out["qw"] = 0.0
    p, q = out["pc"] + out["pf"], out["qc"] + out["qf"]
    out.update(spc=out["pc"] / p, spf=out["pf"] / p, sqc=out["qc"] / q, sqf=out["qf"] / q)
    return out, sig


def positions(apart_fine: bool):
    """Atom positions; with ``apart_fine`` the fine pairs are 3 mm further apart (out of range)."""
    atoms = []
    for i, j, r1, r2, phase, centre, n, g in PAIRS:
        half = 0.5 * (r1 + r2 + g + (3e-3 if apart_fine and phase == "fine" else 0.0))
        c = np.asarray(centre)
        x1, x2 = c + half * n, c - half * n
        x1, x2 = (np.where(x > L, x - 2 * L, np.where(x < -L, x + 2 * L, x)) for x in (x1, x2))
        atoms += [(i, *map(float, x1), r1), (j, *map(float, x2), r2)]
    return sorted(atoms)


def script(procs: str = "") -> str:
    lines = ["units si", "atom_style sphere", "atom_modify map array", "boundary p p p",
             "comm_modify vel yes", procs,
             f"region box block {-L} {L} {-L} {L} {-L} {L}", "create_box 1 box"]
    for i, x, y, z, r in positions(apart_fine=True):
        lines += [f"create_atoms 1 single {x!r} {y!r} {z!r} units box",
                  f"set atom {i} diameter {2 * r!r} density {RHO}"]
    lines += ["pair_style granular/tropdem phase registry", "pair_coeff * *",
              "neighbor 1.0e-3 bin", "timestep 1e-6",
              "compute ph all contact/phases", "compute cl all contact/local",
              "compute pr all pressure NULL virial",
              "thermo_style custom step c_pr[1] c_pr[2] c_pr[3] c_ph[1] c_ph[2] c_ph[3] c_ph[4] "
              + " ".join(f"c_ph[{k}]" for k in range(FIRST, FIRST + len(VALUES))),
              "thermo_modify format float %.17g",
              "contact_registry record", "run 0", "contact_registry freeze"]
    for i, x, y, z, _ in positions(apart_fine=False):
        lines.append(f"set atom {i} x {x!r} y {y!r} z {z!r}")
    lines += ["dump sc all local 1 contacts.dump c_cl[*]",
              # the decks' contact column names (cnames of decks/common/system.in)
              f'dump_modify sc format float %.17g {deck_string("system.in", "cnames")}', "run 0"]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = {}
    for nprocs in (1, 2):
        d = tmp_path_factory.mktemp(f"phase_stress_{nprocs}")
        run_lmp(script("processors 2 1 1" if nprocs == 2 else ""), d, nprocs=nprocs)
        t = thermo_table(d / "log.lammps")
        out[nprocs] = ({k: t[f"c_ph[{FIRST + m}]"][-1] for m, k in enumerate(VALUES)}
                       | {"nc": t["c_ph[1]"][-1], "nf": t["c_ph[2]"][-1],
                          "ngap": t["c_ph[3]"][-1], "nreg": t["c_ph[4]"][-1]}
                       | {f"s{a}": t[f"c_pr[{k + 1}]"][-1] for k, a in enumerate("xyz")}, d)
    return out


def test_the_packing_is_the_one_intended(runs):
    got, _ = runs[1]
    assert (got["nc"], got["nf"], got["ngap"], got["nreg"]) == (3, 2, 1, 3)


@pytest.mark.parametrize("nprocs", [1, 2])
def test_compute_partial_stresses_are_the_closed_form(runs, nprocs):
    want, _ = closed_form()
    got, _ = runs[nprocs]
    scale = abs(want["pc"]) + abs(want["pf"])
    for k in ("pc", "qc", "pf", "qf", "pw", "qw"):
        assert got[k] == pytest.approx(want[k], rel=1e-9, abs=1e-12 * scale), k
    for k in ("spc", "sqc", "spf", "sqf"):
        assert got[k] == pytest.approx(want[k], rel=1e-9), k
    assert got["spc"] + got["spf"] == pytest.approx(1.0, rel=1e-12)
    assert got["sqc"] + got["sqf"] == pytest.approx(1.0, rel=1e-12)
    # the case tests something: both phases carry stress, the shares are not trivial
    assert 0.1 < want["spc"] < 0.9 and want["qc"] != 0 and want["qf"] != 0


@pytest.mark.parametrize("nprocs", [1, 2])
def test_phases_add_up_to_the_virial_stress(runs, nprocs):
    # compute pressure NULL virial: the pair virial / box volume, the periodic cell's stress
    got, _ = runs[nprocs]
    p = (got["sx"] + got["sy"] + got["sz"]) / 3
    q = got["sz"] - 0.5 * (got["sx"] + got["sy"])
    assert got["pc"] + got["pf"] == pytest.approx(p, rel=1e-12)
    assert got["qc"] + got["qf"] == pytest.approx(q, rel=1e-12)


def test_compute_is_rank_independent(runs):
    one, two = runs[1][0], runs[2][0]
    for k in VALUES:
        assert two[k] == pytest.approx(one[k], rel=1e-12, abs=1e-9), k


def test_post_processor_partial_stresses_are_the_closed_form(runs):
    want, sig = closed_form()
    for nprocs in (1, 2):
        frames = list(tp.read_contacts(runs[nprocs][1] / "contacts.dump"))
        row = contact_row(frames[-1], V)
        for phase, key in (("coarse", "c"), ("fine", "f")):
            sym = sig[phase]
            for c, (a, b) in {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2)}.items():
                assert row[f"lw_s{c}_{phase}"] == pytest.approx(sym[a, b], rel=1e-9,
                                                                abs=1e-9 * want["pc"])
            assert row[f"lw_p_{phase}"] == pytest.approx(want["p" + key], rel=1e-9)
            assert row[f"lw_q_axi_{phase}"] == pytest.approx(want["q" + key], rel=1e-9)
            assert row[f"share_p_{phase}"] == pytest.approx(want["sp" + key], rel=1e-9)
            assert row[f"share_q_{phase}"] == pytest.approx(want["sq" + key], rel=1e-9)
        # no walls: no wall term; the phases add up to the stress of all contacts
        assert "lw_p_walls" not in row
        assert row["lw_p_coarse"] + row["lw_p_fine"] == pytest.approx(row["lw_p"], rel=1e-12)


def test_phase_shares_by_hand():
    # p: 30 + 10 kPa -> 0.75 / 0.25; q: 12 − 2 kPa -> 1.2 / −0.2 (the fines unload q)
    s = phase_shares(30e3, 12e3, 10e3, -2e3)
    assert s == pytest.approx({"share_p_coarse": 0.75, "share_p_fine": 0.25,
                               "share_q_coarse": 1.2, "share_q_fine": -0.2})
    # q of the ball-ball contacts below Q_SHARE_MIN p: the share of q is left out
    qc = 0.5 * Q_SHARE_MIN * 40e3
    s = phase_shares(np.array([30e3, 30e3]), np.array([qc, 12e3]), np.array([10e3, 10e3]),
                     np.array([0.0, 0.0]))
    assert np.isnan(s["share_q_coarse"][0]) and s["share_q_coarse"][1] == 1.0
    assert np.all(s["share_p_coarse"] == 0.75)
    assert np.isnan(phase_shares(0.0, 0.0, 0.0, 0.0)["share_p_coarse"])
