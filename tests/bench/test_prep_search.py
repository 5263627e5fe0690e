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


def test_costs_table_ratio_and_seed_range():
    import prep_costs
    s0 = {"e": 0.71, "fine_fraction": 0.715, "Zm_coarse": 1.24, "Zm_fine": 3.14, "A": -0.011}
    s1 = dict(s0, e=0.69, fine_fraction=0.70, A=0.004)
    raw = {"date": "d", "commit": "c", "jobs": 2, "machine": "m", "load0": "0", "load1": "0",
           "rows": [{"name": "base", "label": "paper preset", "status": 0, "cpu": 240.0, "wall": 250.0, "summary": s0},
                    {"name": "dt04", "label": "dtfactor_prep 0.4", "status": 0, "cpu": 120.0, "wall": 130.0, "summary": s1},
                    {"name": "dt05", "label": "dtfactor_prep 0.5", "status": 1, "cpu": 10.0, "wall": 10.0, "summary": {}}],
           "scatter": [s0, s1], "scatter_names": ["mix_e071", "mix_e071_s777"]}
    lines = prep_costs.render(raw).splitlines()
    row = {ln.split(" | ")[0]: ln for ln in lines if ln.startswith("| ")}
    assert row["| dtfactor_prep 0.4"].endswith("| 2.0 | 2.2 | 0.50 |") and "| 0.690 | 70.0 |" in row["| dtfactor_prep 0.4"]
    assert "failed: 1" in row["| dtfactor_prep 0.5 (failed: 1)"] and row["| dtfactor_prep 0.5 (failed: 1)"].endswith("| – |")
    assert "| 0.020 | 1.5 | 0.00 | 0.00 | 0.015 |" in row["| *range over seeds* (mix_e071, mix_e071_s777)"]
