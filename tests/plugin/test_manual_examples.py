"""Every example of the manual pages (pair_styles/doc/*.md, the ```lammps blocks) is a complete
input that runs: a documented example can never crash."""
import re
from pathlib import Path

import pytest

from tests.helpers.lmprun import run_lmp

DOC = Path(__file__).resolve().parents[2] / "pair_styles" / "doc"
BLOCK = re.compile(r"^```lammps\n(.*?)^```", re.S | re.M)


def examples():
    for page in sorted(DOC.glob("*.md")):
        blocks = BLOCK.findall(page.read_text())
        assert blocks, f"{page.name} has no complete example (```lammps block)"
        for k, text in enumerate(blocks):
            yield pytest.param(page.name, text, id=f"{page.stem}-{k}")


@pytest.mark.parametrize("page, text", list(examples()))
def test_example_runs(tmp_path, page, text):
    proc = run_lmp(text, tmp_path, name="in.example", check=False, timeout=300)
    errors = [ln for ln in proc.stdout.splitlines() if "ERROR" in ln]
    assert proc.returncode == 0 and not errors, f"{page}: exit {proc.returncode} {errors}\n{proc.stdout[-3000:]}"
    assert "Total wall time" in proc.stdout, f"{page}: did not run to the end"
