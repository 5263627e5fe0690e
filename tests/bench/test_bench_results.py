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
    for name in reversed(list(results.SECTIONS)):
        results.write_section(name, f"## {name}\n\nfirst {name}\n", out)
    results.write_section("decks", "## decks\n\nsecond decks\n", out)
    got = results.sections(out)
    assert list(got) == list(results.SECTIONS)
    assert got["decks"] == "## decks\n\nsecond decks\n"
    for name in set(results.SECTIONS) - {"decks"}:
        assert got[name] == f"## {name}\n\nfirst {name}\n"
    assert out.read_text().count("first") == len(results.SECTIONS) - 1 and "first decks" not in out.read_text()


def test_an_unknown_section_is_refused(tmp_path):
    with pytest.raises(ValueError, match="unknown section 'thornton'"):
        results.write_section("thornton", "x", tmp_path / "RESULTS.md")


def test_the_report_holds_the_sections_and_no_fragments():
    """bench/RESULTS.md as committed: every section of results.SECTIONS, and no Markdown files
    beside it that a script would include (the stand-alone reports CELLS.md and THORNTON.md
    aside)."""
    assert list(results.sections(results.RESULTS)) == list(results.SECTIONS)
    md = {p.name for p in results.HERE.glob("*.md")}
    assert md == {"RESULTS.md", "CELLS.md", "THORNTON.md"}, md


def test_studies_without_their_raw_numbers_keep_their_tables(tmp_path, monkeypatch):
    """The raw numbers of the time-step and communication studies are git-ignored: in a fresh
    checkout, writing their sections again must give them back as they are, not empty."""
    import comm_study
    import timestep_study
    committed = results.sections(results.RESULTS)
    out = tmp_path / "RESULTS.md"
    out.write_text(results.RESULTS.read_text())
    monkeypatch.setattr(timestep_study, "WORK", tmp_path / "none")
    results.write_section("timestep", timestep_study.report(results.section("timestep", out)), out)
    assert results.sections(out) == committed
    monkeypatch.setattr(comm_study, "WORK", tmp_path / "none")
    monkeypatch.setattr(comm_study, "RESULTS", out)
    comm_study.report()
    assert results.sections(out) == committed


def _comm_raw(n: int, when: str, loops: dict[str, float]) -> dict:
    end = {"q": 1.0, "p": 1.0, "ev": 0.0, "contacts_coarse": 10, "contacts_fine": 5}
    row = {"cpu_pct": 99.0, "Pair": 1.0, "Comm": 0.1, "Modify": 0.1, "Neigh": 0.1,
           "grid": "1x1x1", "Nghost": 0, "end": end}
    return {"t": [f"{when}:00", f"{when[:11]}23:59:00"], "load": ["1 1 1", "2 2 2"],
            "rows": [[n, lab, [dict(row, loop=t)]] for lab, t in loops.items()],
            "commit": "abc1234", "steps": 100, "repeats": 1, "sizes": [n],
            "cases": list(loops)}


def test_a_new_comm_study_is_added_to_the_kept_tables(tmp_path, monkeypatch):
    import json
    import comm_study
    out = tmp_path / "RESULTS.md"
    out.write_text(results.RESULTS.read_text())
    kept = comm_study.table_blocks(results.section("comm", out))
    work = tmp_path / "comm"
    work.mkdir()
    (work / "comm_1.json").write_text(json.dumps(
        _comm_raw(5100, "2026-12-01T10:00", {"1 rank": 4.0, "2 ranks": 2.5})))
    monkeypatch.setattr(comm_study, "WORK", work)
    monkeypatch.setattr(comm_study, "RESULTS", out)
    comm_study.report()
    got = comm_study.table_blocks(results.section("comm", out))
    new = [t for t in got if t not in kept]
    assert len(got) == len(kept) + 1 and len(new) == 1
    assert "2026-12-01 10:00–23:59 UTC, commit abc1234" in new[0]
    # speedup = 1-rank loop / 2-rank loop of the same repeat
    assert "| 2 ranks | 1x1x1 | 2.50 | 1.60 |" in got[new[0]]
    # ordered by N, then date: the new N = 5100 study (Dec 1) is the first table
    assert list(got)[0] == new[0]
    assert {t: got[t] for t in kept} == kept


def _bench_raw(pair: dict[str, float]) -> dict:
    """A run_bench.py raw file: the four models at N = 5100 on 1 rank, one repeat each."""
    mach = {k: k for k in ("cpu", "mem", "gxx", "mpich", "lammps", "os", "python")}
    mach.update(commit="abc1234", dirty_src_files="0", ncores=2)
    cases = []
    for model, p in pair.items():
        r = {"pair": p, "pair_max": p, "pair_min": p, "whole": 2 * p, "pair_cpu": p,
             "whole_cpu": 2 * p, "step_ms": 1.0, "cpu_pct": 100.0, "builds": 3, "neighbors": 10,
             "rss_kb": 50000, "lmp_mem_mb": 10.0, "steps": 100, "atoms": 5100, "procs": 1,
             "neigh": 0.1, "comm": 0.1, "modify": 0.1, "other": 0.1, "output": 0.0}
        cases.append({"key": f"main|{model}|5100|1|multi", "model": model, "natoms": 5100,
                      "nprocs": 1, "neigh": "multi", "group": "main", "state": "none",
                      "results": [r]})
    return {"machine": mach, "cmd": "python bench/run_bench.py --quick",
            "times": ["2026-12-01T10:00:00", "2026-12-01T10:03:00"], "loads": ["1 1 1", "2 2 2"],
            "states": [], "cases": cases}


def test_run_bench_writes_only_its_section(tmp_path, monkeypatch):
    import json
    import run_bench
    out = tmp_path / "RESULTS.md"
    out.write_text(results.RESULTS.read_text())
    committed = results.sections(out)
    raw = tmp_path / "bench.json"
    raw.write_text(json.dumps(_bench_raw({"tropdem": 0.1, "granular": 0.2, "hooke": 0.05,
                                          "mixture": 0.3})))
    monkeypatch.setattr(run_bench, "RUN_DIR", tmp_path / "runs")
    run_bench.main(["--from-raw", str(raw), "--out", str(out)])
    got = results.sections(out)
    assert list(got) == list(results.SECTIONS)
    assert {k: v for k, v in got.items() if k != "bench"} == \
        {k: v for k, v in committed.items() if k != "bench"}
    bench = got["bench"]
    assert bench.startswith("## Pair styles per step, MPI scaling, memory\n")
    assert "Written by `bench/run_bench.py` on 2026-12-01 10:03 UTC, in 3.0 min" in bench
    # tropdem / pair granular: 0.1 / 0.2 (Pair) and 0.2 / 0.4 (whole step)
    assert "| Pair, tropdem / pair granular, N = 5100 | ≤ 0.60 | 0.50 | 0.50 | yes |" in bench
    assert "| whole step, tropdem / pair granular, N = 5100 | ≤ 0.75 | 0.50 | 0.50 | yes |" in bench
    # the section's headings sit under the report's title
    assert not [ln for ln in bench.splitlines() if ln.startswith("# ")]
