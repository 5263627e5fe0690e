"""bench/prep_search.py renders its table from the raw numbers it keeps (a synthetic run)."""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))
import prep_search  # noqa: E402


def row(name, cpu, mu, e, fine=()):
    return {"name": name, "label": prep_search.CASES[name][0], "status": 0, "cpu": cpu, "wall": cpu,
            "e": e, "fine": 0.712, "mu_comp": 0.22, "fraction": 0.35,
            "mu_trials": [f"mu_c search: trial {i + 1} mu_comp {m} -> e = {v} (target 0.71)"
                          for i, (m, v) in enumerate(mu)], "fine_trials": list(fine)}


def test_table_rows_and_ratio_against_the_same_target():
    raw = {"date": "2026-12-22 12:00 UTC", "commit": "abc", "before": "def", "jobs": 2,
           "machine": "2-core test", "load0": "0 0 0", "load1": "0 0 0", "rows": [
               row("e071_before", 600.0, [(0.4, 0.855), (0.2, 0.688), (0.2263, 0.709)], 0.709),
               row("e071_now", 400.0, [(0.4, 0.855), (0.2194, 0.703)], 0.703),
               row("fine071_now", 300.0, [(0.23, 0.712)], 0.712, fine=[
                   "fine search: trial 1 overlaps 2000 fraction 0.35 -> fine share 0.717 (target 0.71), e = 0.7120"])]}
    text = prep_search.render(raw)
    lines = [ln for ln in text.splitlines() if ln.startswith("| target_")]
    assert len(lines) == 3
    assert "| 3: 0.4 → 0.855, 0.2 → 0.688, 0.226 → 0.709 |" in lines[0] and lines[0].endswith("| – |")
    assert lines[1].endswith("| 0.67 |") and "| 6.7 |" in lines[1]
    assert "(fine: 0.35 → 0.717)" in lines[2] and lines[2].endswith("| – |")

