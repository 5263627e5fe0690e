"""validation/skeleton_table.py (issue 26 item 4's table): on synthetic run folders in the
decks' layout, the cells are the run's q, εv and coarse share of q at the listed axial strains
(linear in εa here, so the expected values are exact), the sample's e0 and fine share; a run
that is missing reads "not run"."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import yaml
from tests.helpers.runfolders import write_columns

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "validation"))
import skeleton_table as S  # noqa: E402

CONFIG = yaml.safe_load((ROOT / "workflow" / "config.yaml").read_text())


def test_cells_are_the_runs_values_and_missing_runs_say_so(tmp_path):
    ea = np.linspace(0, 0.20, 201)
    # q = 1000 kPa per unit strain, ev = 0.1 ea, sqc from 0.5 to 0.7
    write_columns(tmp_path / "fast_drained_mixture",
                  {"ea": ea, "q": 1e6 * ea, "ev": 0.1 * ea, "sqc": 0.5 + ea}, wall="0:03:00")
    (tmp_path / "samples").mkdir()
    (tmp_path / "samples" / "mix_e071.json").write_text(
        json.dumps({"e": 0.7071, "fine_fraction": 0.714, "share_p_coarse": 0.612}))
    out = S.table(tmp_path, CONFIG, "fast", S.C.seed_values(CONFIG)[0]).splitlines()
    mix = next(l for l in out if "| extents | fine μr 0.37" in l)
    cells = [c.strip() for c in mix.strip("|").split("|")]
    assert cells[2:5] == ["0.707", "71.4", "0.61"]
    assert cells[5:9] == ["10.0", "50.0", "100.0", "200.0"]     # q at 1/5/10/20 % (kPa)
    assert cells[9] == "2.00"                                    # εv at 20 % (%)
    assert cells[10:14] == ["0.51", "0.55", "0.60", "0.70"]
    touched = next(l for l in out if "| touched | fine μr 0.37" in l)
    assert "not run" in touched


def test_samples_table_reads_each_seeds_summary(tmp_path):
    seeds = S.C.seed_values(CONFIG)[:2]
    (tmp_path / "samples").mkdir()
    summary = {"e": 0.7093, "fine_fraction": 0.7049, "Zm_coarse": 1.2634, "Zm_fine": 3.1, "share_p_coarse": 0.604,
               "rattlers": 221, "A": -0.00512, "registry_pairs": 11885, "mu_comp": 0.22641, "fraction": 0.32612}
    second = "mix_e071" + S.C.seed_suffix(CONFIG, seeds[1])
    (tmp_path / "samples" / f"{second}.json").write_text(json.dumps(summary))
    out = S.samples_table(tmp_path, CONFIG, seeds).splitlines()
    row = next(l for l in out if l.startswith(f"| {second} |"))
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert cells[1:] == ["extents", str(seeds[1]), "0.709", "70.5", "1.26 / 3.10", "0.60", "221",
                         "-0.0051", "11885", "0.2264", "0.3261"]
    first = next(l for l in out if l.startswith("| mix_e071 |"))
    assert "not prepared" in first
    assert sum("| touched |" in l for l in out) == len(seeds)
