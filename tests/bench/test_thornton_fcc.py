"""Closed-form benchmark of both loading cells: Thornton's FCC array of equal spheres under
axisymmetric compression along [001] at constant lateral stress (bench/thornton_fcc.py, the
derivation in bench/THORNTON.md). Peak sigma1/sigma3 = 2 (1 + mu) / (1 - mu).

The periodic array is homogeneous: every sphere is equivalent and the box deformation is the
whole motion, so its peak must match the closed form (tolerance 1 %; measured -0.14 % and
-0.26 %, the change of contact angles by the strain at the peak). The wall cell has a boundary
layer against the frictionless walls: its peak is lower and the deficit shrinks as 1/n with the
number n of cubic cells per side (measured deficit x n = 28.5, 27.7, 27.8 for n = 2, 3, 4 at
mu = 0.5).
"""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.append(str(Path(__file__).resolve().parents[2] / "bench"))
import thornton_fcc as fcc  # noqa: E402
from tests.helpers.lmprun import run_lmp  # noqa: E402


def run(cell, n, mu, workdir):
    """One case of bench/thornton_fcc.py on the tests' engine (lmprun)."""
    run_lmp(fcc.script(cell, n, mu), workdir, name="in.fcc")
    return fcc.result(cell, n, mu, (workdir / "log.lammps").read_text())


@pytest.mark.parametrize("mu", [0.25, 0.5])
def test_periodic_peak_is_the_closed_form(tmp_path, mu):
    r = run("periodic", 2, mu, tmp_path)
    assert r["peak"] == pytest.approx(2 * (1 + mu) / (1 - mu), rel=0.01), r


def test_periodic_without_affine_term_misses_friction(tmp_path):
    """The blind spot the affine term corrects: velocity-only kinematics (`affine no`, what
    LAMMPS' pair granular does with remap x) gives no shear force and a peak of ~2."""
    text = fcc.script("periodic", 2, 0.25).replace(
        "pair_coeff *", "pair_style granular/tropdem phase coarse affine no\npair_coeff *", 1)
    run_lmp(text, tmp_path, name="in.fcc")
    t = fcc.parse_last_run((tmp_path / "log.lammps").read_text())
    peak = max(a / b for a, b in zip(t["v_s1"], t["v_s3"]))
    assert peak < 2.1


def test_wall_cell_boundary_effect_shrinks_with_size(tmp_path):
    mu = 0.5
    cf = 2 * (1 + mu) / (1 - mu)
    deficit = {n: 1 - run("walls", n, mu, tmp_path / f"n{n}")["peak"] / cf for n in (2, 4)}
    assert 0 < deficit[4] < deficit[2]
    # a boundary layer of fixed thickness: deficit ~ 1/n
    assert deficit[4] * 4 == pytest.approx(deficit[2] * 2, rel=0.15), deficit
