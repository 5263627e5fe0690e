"""tropdem_deck grains: d50 by mass and r_min of the spheres present (the lab decks' d50 and
time-step radius, issue 22: no include file written by the preparation), against a direct
Python computation, on 1 and 2 ranks."""
from __future__ import annotations

import numpy as np
import pytest

from tests.helpers.lmprun import run_lmp


def d50_by_mass(d: np.ndarray) -> float:
    """The smallest diameter whose cumulative solid volume (sorted ascending) reaches half."""
    d = np.sort(d)
    cum = np.cumsum(d ** 3)
    return float(d[np.searchsorted(cum, 0.5 * cum[-1])])


def script(d: np.ndarray) -> str:
    rng = np.random.default_rng(3)
    lines = ["units si", "atom_style sphere", "region box block 0 1 0 1 0 1",
             "create_box 1 box"]
    for k, dk in enumerate(d):
        x, y, z = rng.uniform(0.05, 0.95, 3)
        lines += [f"create_atoms 1 single {x} {y} {z}", f"set atom {k + 1} diameter {dk:.17g}"]
    lines += ["tropdem_deck grains", 'print "GRAINS ${tropdem_d50} ${tropdem_rmin}"']
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("nprocs", [1, 2])
def test_grains_d50_by_mass_and_rmin(tmp_path, nprocs):
    # a grading where the number median (many small spheres) and the mass median differ
    d = np.concatenate([np.full(30, 0.002), np.full(5, 0.01), [0.03, 0.03, 0.03, 0.04]])
    np.random.default_rng(1).shuffle(d)
    proc = run_lmp(script(d), tmp_path, nprocs=nprocs)
    line = [ln for ln in proc.stdout.splitlines() if ln.startswith("GRAINS")][-1]
    d50, rmin = map(float, line.split()[1:])
    assert d50 == pytest.approx(d50_by_mass(d), rel=1e-14)
    assert d50_by_mass(d) == 0.03    # the number median is 0.002; 0.04 alone holds < half
    assert rmin == pytest.approx(0.001, rel=1e-14)


def test_grains_without_atoms_is_an_error(tmp_path):
    proc = run_lmp("units si\natom_style sphere\nregion box block 0 1 0 1 0 1\n"
                   "create_box 1 box\ntropdem_deck grains\n", tmp_path, check=False)
    assert "ERROR" in proc.stdout and "tropdem_deck grains: no atoms" in proc.stdout
