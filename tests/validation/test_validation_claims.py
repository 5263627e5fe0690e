"""The claims table (docs/model.md §9) and its verdicts (validation/claims.py): every row has
its measure and resolves in the workflow config; each claim's measure and test, on synthetic
runs built here in the layout the decks write (thermo.txt, summary.json, the sample's .json),
gives "reproduced" when every seed satisfies the paper's statement, "not reproduced" when none
does and "within scatter" when the seeds disagree; "not run" and "not measured" when runs or
columns are missing; the report prints every number with its spread and the summary first."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from tests.helpers.runfolders import write_columns

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation"))
import claims as C  # noqa: E402
import report  # noqa: E402

CONFIG = yaml.safe_load((ROOT / "workflow" / "config.yaml").read_text())
CLAIMS = C.read_claims()
BY_ID = {c["id"]: c for c in CLAIMS}
LEVEL = "fast"


# ----------------------------------------------------------------------------- fake runs
def write_run(runs_dir: Path, key: str, seed: int, cols: dict[str, np.ndarray]) -> None:
    """A run folder as the decks write it (tests/helpers/runfolders.py write_columns)."""
    write_columns(runs_dir / f"{LEVEL}_{key}{C.seed_suffix(CONFIG, seed)}", cols, wall="0:03:00")


def write_sample(runs_dir: Path, key: str, seed: int, data: dict) -> None:
    s = runs_dir / "samples"
    s.mkdir(parents=True, exist_ok=True)
    (s / f"{key}{C.seed_suffix(CONFIG, seed)}.json").write_text(json.dumps(data))


EA20 = np.linspace(0, 0.20, 201)
EA30 = np.linspace(0, 0.30, 301)
EA50 = np.linspace(0, 0.50, 501)


def drained(q_max=200e3, e50=0.01, ev=None, ea=EA20, **extra):
    q = q_max * (1 - np.exp(-ea / e50))
    cols = {"ea": ea, "q": q, "p": 100e3 + q / 3, "ev": 0.1 * ea if ev is None else ev, "e": 0.71 - 0 * ea}
    cols.update(extra)
    return cols


def onset_ev(on, ea=EA20, dil=0.3):
    return np.where(ea < on, 0.02 * ea / on, 0.02 - dil * (ea - on))


def oedometer(knee=None, k0_rises=True):
    """Loading p' 100 kPa -> 3 MPa (e–log p' with a knee at `knee` Pa, none: on the normal
    line from the start), then unloading to 100 kPa; K0 0.5 on loading."""
    pl = np.logspace(5, np.log10(3e6), 120)
    cc, cs, e0 = 0.15, 0.02, 0.7
    if knee is None:
        el = e0 - cc * np.log10(pl / pl[0])
    else:
        el = np.where(pl < knee, e0 - cs * np.log10(pl / pl[0]),
                      e0 - cs * np.log10(knee / pl[0]) - cc * np.log10(pl / knee))
    szz_l = pl * 3 / (1 + 2 * 0.5)
    szz_u = np.logspace(np.log10(szz_l[-1]), 5, 60)[1:]
    ocr_u = szz_l[-1] / szz_u
    k0_u = 0.5 * ocr_u ** 0.5 if k0_rises else 0.5 + 0 * ocr_u
    pu = szz_u * (1 + 2 * k0_u) / 3
    eu = el[-1] + cs * np.log10(ocr_u)
    return {"p": np.r_[pl, pu], "szz": np.r_[szz_l, szz_u], "e": np.r_[el, eu],
            "k0": np.r_[0.5 + 0 * pl, k0_u], "ea": np.linspace(0, 0.1, len(pl) + len(pu))}


def undrained(m_end=1.4, p_end=100e3, p0=100e3, e=0.69, steady=True):
    ea = EA30
    ramp = np.minimum(ea / 0.2, 1.0) if steady else ea / 0.3
    p = p0 + (p_end - p0) * ramp
    return {"ea": ea, "p": p, "q": m_end * p * ramp, "e": e + 0 * ea, "ev": 0 * ea}


def cyclic(drop=0.3, shape="exp"):
    c = np.linspace(0, 50, 2001)
    if shape == "exp":
        r = 1 - drop * (1 - np.exp(-c / 8)) / (1 - np.exp(-50 / 8))
    elif shape == "accelerating":
        r = 1 - drop * (c / 50) ** 2
    else:                                                   # falls, then rises at the end
        r = 1 - drop * np.sin(np.pi * c / 60)
    return {"cycle": c, "p": 100e3 * r, "ea": 0 * c, "q": 0 * c}


def share(pc_frac, ea, start=None):
    """pc, pf, qc, qf columns (the decks' thermo names): coarse share from `start` to `pc_frac`."""
    frac = pc_frac + 0 * ea if start is None else start + (pc_frac - start) * ea / ea[-1]
    p = 100e3 + 0 * ea
    q = 1e5 * ea
    return {"pc": frac * p, "pf": (1 - frac) * p, "qc": frac * q, "qf": (1 - frac) * q}


def fake(cid: str, role: str, good: bool):
    """The data of one role of a claim: a thermo column dict (runs) or a sample summary."""
    if cid == "5.fine_falls":
        n = int(role[1:])
        return {"overlaps": n, "fine_fraction": (0.95 - 0.0001 * n) if good else 0.8 + 0.002 * (n % 1000 == 0)}
    if cid == "7.fine_share":
        return {"fine_fraction": 0.715 if good else 0.80}
    if cid == "7.coarse_skeleton":
        return {**drained(), **share(0.7 if good else 0.2, EA20), "nc": 300 + 0 * EA20, "nf": 700 + 0 * EA20}
    if cid in ("7.coarse_stiffest", "7.fines_ev_over_q"):
        q = {"coarse": 300e3, "mix": 250e3 if cid == "7.fines_ev_over_q" else 200e3, "fine": 100e3}[role]
        ev = {"coarse": -0.02, "mix": 0.04, "fine": 0.05}[role]
        if not good and role == "coarse" and cid == "7.coarse_stiffest":
            q = 150e3
        if not good and role == "mix" and cid == "7.fines_ev_over_q":
            q, ev = 120e3, 0.0
        return drained(q_max=q, ev=ev * EA20 / 0.2)
    if cid == "7.coarse_dilates":
        return drained(ev=onset_ev(0.11 if good else 0.02))
    if cid == "7.fine_contracts":
        return drained(ev=0.3 * EA20 if good else onset_ev(0.10, dil=0.1))
    if cid == "7.mixture_between":
        ev = {"coarse": -0.02, "mix": 0.03 if good else 0.06, "fine": 0.05}[role]
        return drained(ev=ev * EA20 / 0.2)
    if cid == "7.zm_fine_rises":
        return drained(zmf=2 + 100 * (EA20 - 0.03) ** 2, zmc=4 - 5 * EA20 if good else 4 + 5 * EA20)
    if cid == "7.anisotropy_small":
        return {"A": ({"mix": 0.03, "coarse": 0.01, "fine": -0.02}[role]) if good else 0.15}
    if cid == "10.fine_share_prep":
        k = "lo mid hi".split().index(role)
        return {"fine_fraction": (0.6 + 0.1 * k) if good else (0.7 - 0.05 * k)}
    if cid == "10.fine_share_shear":
        k = "lo mid hi".split().index(role)
        f_ = (0.6 + 0.1 * k) if good else 0.7
        return drained(nc=(1 - f_) * 1000 + 0 * EA20, nf=f_ * 1000 + 0 * EA20)
    if cid in ("10.more_dilative", "10.less_on_q"):
        k = "lo mid hi".split().index(role)
        ev_end = [0.03, 0.01, -0.01][k] if good or cid == "10.less_on_q" else [-0.01, 0.01, 0.03][k]
        q = 100e3 + 2e3 * k
        if cid == "10.less_on_q" and not good:
            ev_end, q = 0.03 - 0.001 * k, 100e3 + 50e3 * k
        return drained(q_max=q, ev=ev_end * EA20 / 0.2)
    if cid == "10.csl_up":
        k = "lo mid hi".split().index(role)
        e_end = (0.70 + 0.02 * k) if good else (0.74 - 0.02 * k)
        ev = np.minimum(EA20, 0.1) * 0.2
        return {**drained(q_max=90e3 + 3e3 * k, ev=ev), "e": 0.71 + (e_end - 0.71) * np.minimum(EA20 / 0.1, 1)}
    if cid in ("13.mur_q_late", "13.mur_q_late_other"):
        base = drained(ea=EA50)
        if role == "soft":
            cut = np.clip((EA50 - 0.25) / 0.25, 0, None)
            base["q"] = base["q"] * (1 - 0.2 * cut) if good else 0.5 * base["q"]
        return base
    if cid == "13.coarse_A_early":
        a = 0.1 * EA50
        return drained(ea=EA50, a=a, ac=a + (0.01 if good else 0.1), af=a + (0.1 if good else 0.01))
    if cid == "13.fine_A_late":
        a = 0.05 + 0.1 * EA50
        return drained(ea=EA50, a=a, af=a * (1.05 if good else 1.5), ac=a)
    if cid == "13.fine_forces_end":
        return {**drained(ea=EA50), **share(0.5 if good else 0.8, EA50, start=0.75 if good else 0.8)}
    if cid == "15.ocr_denser":
        if good:
            return oedometer(knee=300e3 if role == "dense" else None)
        return oedometer(knee=None if role == "dense" else 600e3)
    if cid == "15.k0_oc":
        return oedometer(knee=300e3, k0_rises=good)
    if cid == "16.contract_14":
        if good:
            return drained(ev=0.1 * EA20 if role != "p400" else onset_ev(0.15))
        return drained(ev=onset_ev(0.08))
    if cid == "17.one_M":
        m = {"a": 1.40, "b": 1.42, "c": 1.45, "d": 1.43}[role]
        return undrained(m_end=m if good or role != "c" else 2.0, p_end=80e3)
    if cid == "17.e_decides":
        ratio = {"dense": 1.3, "loose": 0.6}[role] if good else {"dense": 0.6, "loose": 1.3}[role]
        return undrained(p_end=100e3 * ratio)
    if cid == "17.one_csl":
        line = lambda p: 1.0 - 0.1 * np.log10(p)  # noqa: E731
        if role in "abcd":
            p_end = {"a": 150e3, "b": 300e3, "c": 600e3, "d": 80e3}[role]
            return undrained(p_end=p_end, e=line(p_end))
        p_end = {"p100": 130e3, "p200": 260e3, "p400": 520e3}[role]
        cols = drained(q_max=1.4 * p_end)
        cols["p"] = p_end + 0 * EA20
        cols["q"] = 1.4 * p_end * (1 - np.exp(-EA20 / 0.01))
        cols["e"] = line(p_end) + (0 if good else 0.1) + 0 * EA20
        return cols
    if cid == "19.amplitude":
        drop = {"a02": 0.2, "a05": 0.4, "a10": 0.6}[role]
        return cyclic(drop if good else 0.8 - drop)
    if cid == "19.cycles":
        return cyclic(0.4, "exp" if good or role != "a05" else "rises")
    if cid == "19.fast_then_slow":
        return cyclic(0.5, "exp" if good else "accelerating")
    raise KeyError(cid)


def build(tmp_path: Path, cid: str, goods: list[bool]) -> C.Loader:
    """The runs and samples of claim cid, seed by seed (goods[k]: the k-th seed satisfies it)."""
    runs_dir = tmp_path / "runs" / "paper"
    claim = BY_ID[cid]
    seeds = C.group_seeds(CONFIG, LEVEL, claim["group"])
    for seed, good in zip(seeds, goods):
        for role, (kind, key) in C.claim_items(claim, CONFIG).items():
            data = fake(cid, role, good)
            if kind == "run":
                write_run(runs_dir, key, seed, data)
            else:
                write_sample(runs_dir, key, seed, data)
    return C.Loader(CONFIG, runs_dir, LEVEL)


# ----------------------------------------------------------------------------- the table
def test_every_row_has_its_measure_and_resolves():
    assert {c["id"] for c in CLAIMS} == set(C.MEASURES)
    for c in CLAIMS:
        assert c["group"] in CONFIG["groups"], c["id"]
        items = C.claim_items(c, CONFIG)
        assert items and all(k in CONFIG["runs" if kind == "run" else "samples"] for kind, k in items.values())
    # the missing claims of issue 27 are rows of the table
    for cid in ("7.coarse_skeleton", "7.fines_ev_over_q", "17.e_decides", "17.one_csl", "13.fine_forces_end"):
        assert cid in BY_ID
    # Fig. 13: the primary reading is the config's, the other the other one
    g = CONFIG["groups"]["13"]
    other = next(k for k in g["readings"] if k != g["primary"])
    assert C.claim_items(BY_ID["13.mur_q_late"], CONFIG)["soft"] == ("run", g["readings"][g["primary"]])
    assert C.claim_items(BY_ID["13.mur_q_late_other"], CONFIG)["soft"] == ("run", g["readings"][other])


def test_malformed_table_is_an_error(tmp_path):
    doc = (ROOT / "docs" / "model.md").read_text()
    for old, new, word in (("| min_drop = 5 |", "| min_drop = five |", "parameter 'min_drop = five'"),
                           ("| mix = sample:mix_e071 |", "| mix = mix_e071 |", "runs entry"),
                           ("| passes when |", "| passes |", "columns")):
        p = tmp_path / "model.md"
        p.write_text(doc.replace(old, new, 1))
        with pytest.raises(ValueError, match="ERROR:.*" + word.split("'")[0]):
            C.read_claims(p)
    bad = dict(CONFIG, groups=dict(CONFIG["groups"], **{"13": dict(CONFIG["groups"]["13"], primary="nope")}))
    with pytest.raises(ValueError, match="ERROR: claim 13.mur_q_late: reading:primary"):
        C.claim_items(BY_ID["13.mur_q_late"], bad)


def test_combine_is_the_documented_rule():
    assert C.combine(True, [True, True, True]) == C.REPRODUCED
    assert C.combine(False, [False, False, False]) == C.NOT_REPRODUCED
    assert C.combine(True, [True, False, True]) == C.WITHIN
    assert C.combine(False, [True, False, False]) == C.WITHIN
    assert C.combine(False, [True, True, True]) == C.WITHIN      # the means disagree with the seeds
    assert C.combine(True, [True]) == C.REPRODUCED and C.combine(False, [False]) == C.NOT_REPRODUCED


# ----------------------------------------------------------------------------- each claim
@pytest.mark.parametrize("cid", [c["id"] for c in CLAIMS])
def test_claim_passes_and_fails(tmp_path, cid):
    """Every seed satisfying the statement -> reproduced, with every number's spread over the
    seeds; no seed -> not reproduced; one seed of three failing -> within scatter."""
    group = BY_ID[cid]["group"]
    n = len(C.group_seeds(CONFIG, LEVEL, group))
    res = C.evaluate(BY_ID[cid], CONFIG, build(tmp_path / "good", cid, [True] * n))
    assert res["verdict"] == C.REPRODUCED, (cid, res["numbers"])
    assert res["passing"] == n and all(v[2] == n for v in res["numbers"].values())
    if n > 1:
        assert "±" in C.ours(res) and f"({n} seeds)" in C.ours(res)
    else:
        assert "(1 seed)" in C.ours(res)
    res = C.evaluate(BY_ID[cid], CONFIG, build(tmp_path / "bad", cid, [False] * n))
    assert res["verdict"] == C.NOT_REPRODUCED, (cid, res["numbers"])
    if n > 1:
        res = C.evaluate(BY_ID[cid], CONFIG, build(tmp_path / "mixed", cid, [True, False] + [True] * (n - 2)))
        assert res["verdict"] == C.WITHIN and res["passing"] == n - 1, (cid, res["numbers"])


def test_missing_runs_and_columns(tmp_path):
    """No run -> not run; some seeds only -> the verdict on those, said; the coarse share of p, q
    without its thermo columns -> not measured."""
    loader = C.Loader(CONFIG, tmp_path / "none", LEVEL)
    res = C.evaluate(BY_ID["7.coarse_stiffest"], CONFIG, loader)
    assert res["verdict"] == C.NOT_RUN and "missing: run drained_" in C.ours(res)
    res = C.evaluate(BY_ID["7.coarse_stiffest"], CONFIG, build(tmp_path / "two", "7.coarse_stiffest", [True, True]))
    assert res["verdict"] == C.REPRODUCED and "(2 seeds of 3)" in C.ours(res)
    runs_dir = tmp_path / "nocols" / "runs" / "paper"
    for seed in C.level_seeds(CONFIG, LEVEL):
        write_run(runs_dir, "drained_mixture", seed, drained(nc=300 + 0 * EA20, nf=700 + 0 * EA20))
    res = C.evaluate(BY_ID["7.coarse_skeleton"], CONFIG, C.Loader(CONFIG, runs_dir, LEVEL))
    assert res["verdict"] == C.NOT_MEASURED and "no thermo column pc" in C.ours(res)


def test_claims_read_the_papers_words_fairly(tmp_path):
    """Cases the issue names: a sample more isotropic than A = 0.02 passes; a Fig. 16 run still
    contracting at 20 % passes; an oedometer curve that yields at once counts as OCR 1; an
    undrained run whose q/p' still rises at its end fails one M."""
    runs_dir = tmp_path / "runs" / "paper"
    seeds = C.level_seeds(CONFIG, LEVEL)
    for seed in seeds:
        for k in ("mix_e071", "coarse_mix", "fine_mix"):
            write_sample(runs_dir, k, seed, {"A": 0.001})
        for k in ("drained_p100", "drained_p200", "drained_p400"):
            write_run(runs_dir, k, seed, drained(ev=0.1 * EA20))
        for k, steady in (("und_e069_p100", True), ("und_e069_p300", True), ("und_p510", False),
                          ("und_e082_p100", True)):
            write_run(runs_dir, k, seed, undrained(steady=steady))
    write_run(runs_dir, "oedo_e066", seeds[0], oedometer(knee=300e3))
    write_run(runs_dir, "oedo_e090", seeds[0], oedometer(knee=None))
    loader = C.Loader(CONFIG, runs_dir, LEVEL)
    assert C.evaluate(BY_ID["7.anisotropy_small"], CONFIG, loader)["verdict"] == C.REPRODUCED
    res = C.evaluate(BY_ID["16.contract_14"], CONFIG, loader)
    assert res["verdict"] == C.REPRODUCED
    assert res["numbers"]["smallest εa at the largest contraction (%)"][0] == pytest.approx(20)
    res = C.evaluate(BY_ID["15.ocr_denser"], CONFIG, loader)
    assert res["verdict"] == C.REPRODUCED and res["numbers"]["OCR looser"][0] == 1.0
    assert res["numbers"]["OCR denser"][0] == pytest.approx(3.0, rel=0.1)
    res = C.evaluate(BY_ID["17.one_M"], CONFIG, loader)
    assert res["verdict"] == C.NOT_REPRODUCED and res["numbers"]["spread of M (%)"][0] == pytest.approx(0, abs=1e-9)


def test_spread_is_the_sample_standard_deviation(tmp_path):
    """ours(): mean ± sd (ddof 1) over the seeds, computed here from the three fine shares."""
    runs_dir = tmp_path / "runs" / "paper"
    shares = [0.69, 0.72, 0.75]
    for seed, s in zip(C.level_seeds(CONFIG, LEVEL), shares):
        write_sample(runs_dir, "mix_e071", seed, {"fine_fraction": s})
    res = C.evaluate(BY_ID["7.fine_share"], CONFIG, C.Loader(CONFIG, runs_dir, LEVEL))
    mean, sd, n = res["numbers"]["fine share (%)"]
    assert (mean, sd, n) == (pytest.approx(72.0), pytest.approx(3.0), 3)
    assert "fine share (%) 72 ± 3 (3 seeds)" in C.ours(res) and res["verdict"] == C.WITHIN


# ----------------------------------------------------------------------------- the report
def test_section_and_summary(tmp_path, monkeypatch):
    """A section has a claims table row per claim of its group with the verdicts computed here;
    REPORT.md starts with the summary of every claim of the table ('not run' for the groups
    without a section) and keeps the commits-since column."""
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "17.one_csl", [True] * 3)       # its runs satisfy the group's other claims too
    text = report.section(CONFIG, LEVEL, "17", tmp_path)
    rows = report.claim_rows(text)
    assert [r[0] for r in rows] == ["`17.one_M`", "`17.e_decides`", "`17.one_csl`"]
    assert [r[-1] for r in rows] == ["**reproduced**"] * 3
    assert "seeds 12345, 777, 4242" in text and "± " in text
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    (out / "sections" / "fig17.md").write_text(text)
    cfg = dict(CONFIG, levels=dict(CONFIG["levels"], fast=dict(CONFIG["levels"]["fast"], out=str(out))))
    full = report.assemble(cfg, LEVEL, out / "REPORT.md")
    assert full.index("## Summary") < full.index("| figure group |") < full.index("## " + CONFIG["groups"]["5"]["title"])
    summary = full[full.index("## Summary"):full.index("| figure group |")]
    for c in CLAIMS:
        assert f"| `{c['id']}` |" in summary
    assert summary.count("**reproduced**") == 3
    assert summary.count("**not run**") == len(CLAIMS) - 3
    assert f"3 reproduced, {len(CLAIMS) - 3} not run of {len(CLAIMS)} claims." in summary
    assert "commits changing" in full and "not run (`make paper LEVEL=fast FIG=5`)" in full
    # the campaign's time: 7 runs x 3 seeds of 3 min, the drained ones (groups 16 and 17) once
    assert "wall time of the 21 distinct jobs found (samples and runs, each once): 1.05 h, 1.05 core-hours" in full


def test_report_lists_open_claims_and_prints_the_table(tmp_path, monkeypatch, capsys):
    """assemble: the claims not reproduced or within scatter, with their numbers, and every
    group's notes under one heading; `report.py claims` prints every row as read."""
    monkeypatch.chdir(tmp_path)
    build(tmp_path, "16.contract_14", [False, False, False])
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    (out / "sections" / "fig16.md").write_text(report.section(CONFIG, LEVEL, "16", tmp_path))
    cfg = dict(CONFIG, levels=dict(CONFIG["levels"], fast=dict(CONFIG["levels"]["fast"], out=str(out))))
    full = report.assemble(cfg, LEVEL, out / "REPORT.md")
    block = full[full.index("## Not reproduced, and what differs"):full.index("| figure group |")]
    assert "- `16.contract_14` (not reproduced): Fig. 16:" in block
    assert "smallest εa at the largest contraction (%) 8 ± 0;" in block and "(3 seeds)" in block
    for g in CONFIG["groups"].values():
        for n in g.get("notes", []):
            assert n in block
    assert report.main(["claims"]) == 0
    listing = capsys.readouterr().out
    assert all(f"| {c['id']} |" in listing for c in CLAIMS)
    assert "soft = run:" + CONFIG["groups"]["13"]["readings"][CONFIG["groups"]["13"]["primary"]] in listing
