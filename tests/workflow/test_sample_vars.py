"""workflow/sample_vars.py: the options a sample takes from another's summary .json."""
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow"))
import sample_vars  # noqa: E402


def test_deck_args_in_the_order_asked(tmp_path):
    js = tmp_path / "mix.json"
    js.write_text(json.dumps({"overlaps": 2000, "fraction": 0.3283, "mu_comp": 0.2296, "e": 0.71}))
    assert sample_vars.deck_args(js, ["fraction", "overlaps"]) == \
        ["-var", "fraction", "0.3283", "-var", "overlaps", "2000"]


def test_a_summary_without_the_value_names_it(tmp_path):
    js = tmp_path / "old.json"
    js.write_text(json.dumps({"overlaps": 2000, "mu_comp": 0.2}))
    with pytest.raises(SystemExit, match=r"old.json: no fraction"):
        sample_vars.deck_args(js, list(sample_vars.TAKES["compaction_of"]))
