"""Every summary names what made it: tropdem_json's provenance keys, the launcher's commit of
the deck's checkout, and the report citing the runs' own commits."""
from __future__ import annotations

import datetime as dt
import json
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from tests.helpers.lmprun import run_lmp
from tropdem_plugin.launch import input_commit

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "validation"))
import report  # noqa: E402

SCRIPT = """units si
tropdem_json out.json a 1 b text
"""


def _git(*args: str) -> str:
    return subprocess.run(["git", "-C", str(REPO), *args], capture_output=True, text=True).stdout.strip()


@pytest.mark.parametrize("nprocs", [1, 2])
def test_summary_records_engine_ranks_host_time(tmp_path, monkeypatch, nprocs):
    monkeypatch.delenv("TROPDEM_COMMIT", raising=False)
    before = dt.datetime.now(dt.timezone.utc).replace(microsecond=0)
    proc = run_lmp(SCRIPT, tmp_path, nprocs=nprocs)
    data = json.loads((tmp_path / "out.json").read_text())
    assert data["a"] == 1 and data["b"] == "text"
    # the version LAMMPS prints in its first line, e.g. "LAMMPS (22 Jul 2025 - Update 4)"
    # (LAMMPS' version string is the date; the banner may add the update)
    banner = proc.stdout.split("LAMMPS (", 1)[1].split(")", 1)[0]
    assert data["lammps_version"] and banner.startswith(data["lammps_version"])
    assert data["mpi_ranks"] == nprocs
    assert data["host"] == socket.gethostname()
    when = dt.datetime.strptime(data["written_utc"], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=dt.timezone.utc)
    assert before - dt.timedelta(seconds=1) <= when <= dt.datetime.now(dt.timezone.utc)
    # the input is outside a git checkout: no commit to record
    assert data["tropdem_commit"] == "unknown"


def test_summary_records_the_launchers_commit(tmp_path, monkeypatch):
    monkeypatch.setenv("TROPDEM_COMMIT", "0123abcd+dirty")
    run_lmp(SCRIPT, tmp_path)
    assert json.loads((tmp_path / "out.json").read_text())["tropdem_commit"] == "0123abcd+dirty"


def test_input_commit_is_the_decks_checkout(tmp_path):
    if not _git("rev-parse", "HEAD"):
        pytest.skip("not a git checkout")
    head = _git("rev-parse", "--short=12", "HEAD")
    dirty = _git("status", "--porcelain", "--untracked-files=no", "--", "decks", "pair_styles")
    expected = head + ("+dirty" if dirty else "")
    assert input_commit(["-var", "x", "1", "-in", str(REPO / "decks" / "prepare.in")]) == expected
    assert input_commit(["-i", str(REPO / "decks" / "prepare.in")]) == expected
    (tmp_path / "in.x").write_text("units si\n")
    assert input_commit(["-in", str(tmp_path / "in.x")]) == ""
    assert input_commit(["-var", "a", "b"]) == ""


def test_report_cites_the_runs_commits(tmp_path):
    a, b, c = (tmp_path / n for n in ("a.json", "b.json", "c.json"))
    a.write_text(json.dumps({"tropdem_commit": "abc123"}))
    b.write_text(json.dumps({"tropdem_commit": "abc123"}))
    c.write_text(json.dumps({"q": 1.0}))
    assert report.run_commits([a, b]) == "abc123"
    assert report.run_commits([a, c, tmp_path / "missing.json"]) == "abc123, not recorded"
    assert report.run_commits([]) == "–"
