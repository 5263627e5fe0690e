"""bench/results.py: bench/RESULTS.md is one file of sections, each written by its script; a
script rewrites its own section and leaves the others as they were."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.append(str(Path(__file__).resolve().parents[2] / "bench"))
import results  # noqa: E402


def test_a_section_is_written_and_read_back(tmp_path):
    out = tmp_path / "RESULTS.md"
    results.write_section("decks", "## Time to solution of the decks\n\n| a | b |\n", out)
    text = out.read_text()
    assert text.startswith(results.HEAD)
    assert results.section("decks", out) == "## Time to solution of the decks\n\n| a | b |\n"
    assert results.section("comm", out) is None


def test_rewriting_one_section_keeps_the_others_in_order(tmp_path):
    out = tmp_path / "RESULTS.md"
    # written in another order than the file's: the file follows results.SECTIONS
    for name in ("comm", "bench", "timestep", "decks"):
        results.write_section(name, f"## {name}\n\nfirst {name}\n", out)
    results.write_section("decks", "## decks\n\nsecond decks\n", out)
    got = results.sections(out)
    assert list(got) == list(results.SECTIONS)
    assert got["decks"] == "## decks\n\nsecond decks\n"
    for name in ("bench", "timestep", "comm"):
        assert got[name] == f"## {name}\n\nfirst {name}\n"
    assert out.read_text().count("first") == 3 and "first decks" not in out.read_text()


def test_an_unknown_section_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown section 'thornton'"):
        results.write_section("thornton", "x", tmp_path / "RESULTS.md")
