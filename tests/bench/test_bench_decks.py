"""bench/deck_times.py: the step count of a lab test from its strain path (closed form), the
projection of each figure group from measured deck times, and the raw-number round trip."""
from __future__ import annotations

import argparse
import datetime as dt
import json
import math
import sys
from pathlib import Path

import pytest

sys.path.append(str(Path(__file__).resolve().parents[2] / "bench"))
import deck_times  # noqa: E402


def test_lab_steps_drained_is_path_over_rate_times_dt():
    # paper preset (decks/common/defaults.in, preset_paper.in): rho 2710, E_max 370 MPa,
    # r_min 2 mm, dtfactor 0.4, d50 12.64 mm; rate = I sqrt(p0/rho)/d50
    rate = 1e-3 * math.sqrt(1e5 / 2710.0) / 0.01264
    dt_lab = 0.4 * 2e-3 * math.sqrt(8 * 2710.0 / (3 * 370e6))
    no_loops = {"ea_max": 0.2, "loop1": 1, "loop2": 1, "loop3": 1}
    assert deck_times.lab_steps("triaxial_drained", no_loops, 1e-3) == math.ceil(0.2 / (rate * dt_lab))
    # three unload-reload loops of depth 0.5 % add 3 x 2 x 0.005 of path
    assert deck_times.lab_steps("triaxial_drained", {"ea_max": 0.2}, 1e-3) == \
        math.ceil(0.23 / (rate * dt_lab))
    # the paper's rate is ten times lower: ten times the steps
    assert deck_times.lab_steps("triaxial_drained", no_loops, 1e-4) == \
        pytest.approx(10 * deck_times.lab_steps("triaxial_drained", no_loops, 1e-3), abs=10)


def _measured(step_ms: float, prep_s: float, prep_e_s: float) -> list[dict]:
    row = {"preset": "paper", "ranks": 1, "atoms": 5100}
    return [dict(row, label="prepare", steps=1000, loop=prep_s, wall=prep_s, us_atom_step=0.1),
            dict(row, label="prepare, target_e 0.71", steps=1000, loop=prep_e_s, wall=prep_e_s,
                 us_atom_step=0.1),
            dict(row, label="drained to 20 %, I = 1e-3", steps=100000, loop=step_ms * 100.0,
                 wall=step_ms * 100.0, us_atom_step=0.2)]


def _all_groups_fast_hours(text: str, title: str) -> float:
    block = text[text.index(title):]
    line = next(ln for ln in block.splitlines() if ln.startswith("| **all groups**"))
    return float(line.split("|")[5])


def test_projection_from_measured_decks_scales_with_the_step_cost(tmp_path):
    when = dt.datetime(2026, 12, 15, 22, 34)
    title = "**Projection for each figure group from the decks measured above**"
    hours = []
    for step_ms in (10.0, 20.0):    # large enough for the table's 0.1 h rounding
        out = tmp_path / f"RESULTS_{step_ms}.md"
        deck_times.write(_measured(step_ms, 0.0, 0.0), [], out, when, "0 0 0", "0 0 0", None,
                         at="abc1234")
        text = out.read_text()
        assert "commit abc1234" in text
        hours.append(_all_groups_fast_hours(text, title))
    # no preparation time: the total is steps x cost per step, so twice the cost, twice the hours
    assert hours[0] > 0 and hours[1] == pytest.approx(2 * hours[0], rel=0.02)
    # without the paper-size rows there is nothing to project from
    out = tmp_path / "RESULTS_quick.md"
    deck_times.write([dict(r, preset="quick") for r in _measured(1.0, 0, 0)], [], out, when,
                     "0 0 0", "0 0 0", None)
    assert title not in out.read_text()


def test_decks_raw_round_trip_runs_nothing(tmp_path, monkeypatch):
    raw = tmp_path / "decks.json"
    raw.write_text(json.dumps({"when": "2026-12-15T22:34:04", "load0": "1 1 1", "load1": "2 2 2",
                               "commit": "abc1234", "measured": _measured(1.18, 108.0, 782.0)}))
    monkeypatch.setattr(deck_times, "RESULTS", tmp_path / "RESULTS.md")
    monkeypatch.setattr(deck_times, "PAPER_RAW", tmp_path / "none.json")
    monkeypatch.setattr(deck_times, "measure", lambda *a, **k: pytest.fail("ran the decks"))
    args = argparse.Namespace(decks_raw=raw, decks_paper=True, campaign_only=False,
                              campaign_logs=None, campaign_note="", projection=None)
    deck_times.main_decks(args, log=lambda *_: None)
    text = deck_times.section("decks", tmp_path / "RESULTS.md")
    assert "2026-12-15 22:34 UTC, commit abc1234" in text
    assert "1.18 ms per step" in text and "13.0 min per sample prepared with target_e" in text


def test_a_run_without_the_paper_decks_keeps_their_table(tmp_path, monkeypatch):
    """make bench's quick deck times must not erase the paper-size rows (hours to measure)."""
    kept = tmp_path / "decks_paper.json"
    kept.write_text(json.dumps({"when": "2026-12-15T22:34:04", "load0": "1 1 1", "load1": "2 2 2",
                                "commit": "abc1234", "measured": _measured(1.18, 108.0, 782.0)}))
    quick = [dict(r, preset="quick", label=f"quick {i}") for i, r in enumerate(_measured(1, 1, 1))]
    monkeypatch.setattr(deck_times, "RESULTS", tmp_path / "RESULTS.md")
    monkeypatch.setattr(deck_times, "ROOT", tmp_path)
    monkeypatch.setattr(deck_times, "WORK", tmp_path / "work")
    monkeypatch.setattr(deck_times, "PAPER_RAW", kept)
    monkeypatch.setattr(deck_times, "measure", lambda *a, **k: quick)
    args = argparse.Namespace(decks_raw=None, decks_paper=False, campaign_only=False,
                              campaign_logs=None, campaign_note="", projection=None)
    deck_times.main_decks(args, log=lambda *_: None)
    text = deck_times.section("decks", tmp_path / "RESULTS.md")
    assert "| quick | quick 0 |" in text
    assert "| paper | drained to 20 %, I = 1e-3 | 1 | 100000 | 118.0 |" in text
    assert "commit abc1234" in text and "1.18 ms per step" in text
    assert json.loads(kept.read_text())["commit"] == "abc1234"    # not overwritten


def test_a_run_without_campaign_logs_keeps_the_campaign_table(tmp_path, monkeypatch):
    """The campaign's logs are read once (they are not kept): a later --decks run without
    --campaign-logs keeps the table as written, and only that run's own rows change."""
    out = tmp_path / "RESULTS.md"
    log = tmp_path / "logs" / "drained.out"
    log.parent.mkdir()
    log.write_text("LAMMPS (22 Jul 2025 - Update 4)\n   Step          Time\n         0   0\n"
                   "       100   0.001\nLoop time of 12.5 on 1 procs for 100 steps with 5100 atoms\n"
                   "\n98.0% CPU use with 1 MPI tasks x 1 OpenMP threads\nTotal wall time: 0:00:13\n")
    monkeypatch.setattr(deck_times, "RESULTS", out)
    monkeypatch.setattr(deck_times, "WORK", tmp_path / "work")
    monkeypatch.setattr(deck_times, "PAPER_RAW", tmp_path / "none.json")
    first = [dict(r, preset="quick", label="first") for r in _measured(1, 1, 1)[:1]]
    second = [dict(r, preset="quick", label="second") for r in _measured(1, 1, 1)[:1]]
    args = argparse.Namespace(decks_raw=None, decks_paper=False, campaign_only=False,
                              campaign_logs=log.parent, campaign_note="", projection=None)
    monkeypatch.setattr(deck_times, "measure", lambda *a, **k: first)
    deck_times.main_decks(args, log=lambda *_: None)
    table = deck_times.campaign_block(deck_times.section("decks", out))
    assert table and "| drained | yes | 1 | 100 | 12 |" in table
    monkeypatch.setattr(deck_times, "measure", lambda *a, **k: second)
    deck_times.main_decks(argparse.Namespace(**dict(vars(args), campaign_logs=None)),
                          log=lambda *_: None)
    text = deck_times.section("decks", out)
    assert "| quick | second |" in text and "| quick | first |" not in text
    assert deck_times.campaign_block(text) == table
