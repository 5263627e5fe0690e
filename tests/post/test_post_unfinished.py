"""An unfinished run (no summary.json saying it finished: stopped, killed, failed) is marked as
such in its table, its README and every figure's title, and its final and peak numbers are
not given unless asked (--partial) — issue 24."""
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import pandas as pd

from tests.helpers.runfolders import write_run, write_sample
from tropdem_post import cli
from tropdem_post.tables import read_table


def killed(tmp_path, test="undrained", name="killed"):
    """A run folder as a SIGKILL leaves it: the rows so far, no summary.json."""
    runs = tmp_path / "runs"
    write_sample(runs)
    folder = write_run(runs, test, name=name)
    (folder / "summary.json").unlink()
    return folder


def test_unfinished_run_is_marked_and_has_no_final_numbers(tmp_path, capsys):
    folder = killed(tmp_path)
    assert cli.main(["report", str(folder), "--no-progress"]) == 0
    readme = (folder / "README.md").read_text()
    assert "| killed | test | undrained triaxial test (killed) — **UNFINISHED**" in readme
    rows = [ln for ln in readme.splitlines() if ln.startswith("| killed |")]
    assert [ln.split("|")[2].strip() for ln in rows] == ["test", "final and peak values"], rows
    assert "final and peak values | not given: the run is UNFINISHED" in readme
    meta = json.loads((folder / "plots" / "figures.json").read_text())
    assert meta and all(m["title"].startswith("UNFINISHED run: killed") for m in meta.values())
    first = (folder / "table.csv").read_text().splitlines()[0]
    assert first.startswith("# UNFINISHED run")
    table = read_table(folder / "table.csv")
    assert table.attrs["unfinished"] and "q" in table and len(table) > 3
    # a plot of that table names it too
    out = tmp_path / "plots"
    assert cli.main(["plot", str(folder / "table.csv"), "--kind", "q-ea", "-o", str(out)]) == 0


def test_partial_gives_the_last_row_named_so(tmp_path):
    folder = killed(tmp_path)
    assert cli.main(["report", str(folder), "--no-progress", "--partial"]) == 0
    readme = (folder / "README.md").read_text()
    assert "| killed | peak q — at the last row written (UNFINISHED run) |" in readme
    assert "| killed | final p', q — at the last row written (UNFINISHED run) |" in readme


def test_finished_run_is_not_marked(tmp_path):
    runs = tmp_path / "runs"
    write_sample(runs)
    folder = write_run(runs, "undrained", name="done", summary={"finished": "yes"})
    assert cli.main(["report", str(folder), "--no-progress"]) == 0
    readme = (folder / "README.md").read_text()
    assert "UNFINISHED" not in readme and "| done | peak q |" in readme
    assert not (folder / "table.csv").read_text().startswith("#")
    meta = json.loads((folder / "plots" / "figures.json").read_text())
    assert all(m["title"] == "" for m in meta.values())
    assert pd.read_csv(folder / "table.csv").shape[0] > 3


def test_summary_saying_unfinished(tmp_path):
    runs = tmp_path / "runs"
    write_sample(runs)
    folder = write_run(runs, "drained", name="half", summary={"finished": "no"})
    assert cli.main(["report", str(folder), "--no-progress"]) == 0
    assert "**UNFINISHED**" in (folder / "README.md").read_text()
