"""compute tropdem/stress (the periodic cell's sigma, p', q, I) against the pressure compute's
tensor and the definitions p' = tr(sigma)/3, q = s_zz - (s_xx + s_yy)/2, I = |rate| d50
sqrt(rho/p') (docs/model.md §7-8), evaluated here in Python from the printed tensor; bad input
names the keyword."""
import math
import re

import pytest

from tests.helpers.lmprun import error_line, run_lmp

D50, RHO = 6e-3, 2710.0

BASE = """units si
atom_style sphere
atom_modify map array
boundary p p p
{atoms}
pair_style granular/tropdem phase coarse
pair_coeff * *
neighbor 1e-3 bin
comm_modify vel yes
timestep 1e-6
fix nve all nve/sphere
compute pv all pressure NULL virial
variable r equal -0.5
{compute}
run 0
"""
# four spheres, two overlapping pairs (one along x, one along z): an anisotropic stress
OVERLAPS = """region box block 0 0.05 0 0.05 0 0.05
create_box 1 box
create_atoms 1 single 0.010 0.010 0.010
create_atoms 1 single 0.0148 0.010 0.010
create_atoms 1 single 0.030 0.030 0.030
create_atoms 1 single 0.0305 0.030 0.0347
set type 1 diameter 0.005 density 2710"""
APART = OVERLAPS.replace("0.0148", "0.020").replace("0.0347", "0.040")
PRINT = ('print "PV $(c_pv[1]:%.17g) $(c_pv[2]:%.17g) $(c_pv[3]:%.17g)"\n'
         'print "ST $(c_st[1]:%.17g) $(c_st[2]:%.17g) $(c_st[3]:%.17g) $(c_st[4]:%.17g) '
         '$(c_st[5]:%.17g) $(c_st[6]:%.17g)"\n')
STRESS = f"compute st all tropdem/stress pv rate v_r d50 {D50} rho {RHO}"


def printed(out: str, tag: str) -> list[list[float]]:
    return [[float(v) for v in m.split()] for m in re.findall(rf"^{tag} (.*)$", out, re.M)]


def test_values_follow_the_pressure_tensor(tmp_path):
    # the rate variable is looked up at each use: redefined, the next evaluation follows it
    script = BASE.format(atoms=OVERLAPS, compute=STRESS) + PRINT + "variable r equal 2.0\nrun 0\n" + PRINT
    out = run_lmp(script, tmp_path).stdout
    pv, st = printed(out, "PV"), printed(out, "ST")
    assert len(pv) == len(st) == 2
    for (sx, sy, sz), vals, rate in zip(pv, st, (0.5, 2.0)):
        assert sx > 0 and sz > 0 and abs(sz - sx) > 0.1 * sx     # compressed, anisotropic
        assert vals[:3] == [sx, sy, sz]
        p = (sx + sy + sz) / 3
        assert vals[3] == pytest.approx(p, rel=1e-15)
        assert vals[4] == pytest.approx(sz - (sx + sy) / 2, rel=1e-14)
        assert vals[5] == pytest.approx(rate * D50 * math.sqrt(RHO / p), rel=1e-14)


def test_no_stress_no_inertial_number(tmp_path):
    out = run_lmp(BASE.format(atoms=APART, compute=STRESS) + PRINT, tmp_path).stdout
    assert printed(out, "ST") == [[0.0] * 6]


CASES = [
    ("compute st all tropdem/stress pv rate 1 d50 1e-3", ["expected", "PRESSURE-ID rate R"]),
    ("compute st all tropdem/stress pv rate 1 d50 1e-3 rh 2710", ["unknown keyword 'rh'"]),
    ("compute st all tropdem/stress pv rate 1 rate 2 d50 1e-3", ["'rate' given twice"]),
    ("compute st all tropdem/stress pv rate 1 d50 0 rho 2710", ["'d50'", "> 0"]),
    ("compute st all tropdem/stress pv rate 1 d50 1e-3 rho -1", ["'rho'", "> 0"]),
    ("compute st all tropdem/stress pv rate abc d50 1e-3 rho 2710", ["'abc'", "'rate'", "not a number"]),
    ("compute st all tropdem/stress nothere rate 1 d50 1e-3 rho 2710", ["'nothere'", "pressure compute"]),
    ("compute ke all ke\ncompute st all tropdem/stress ke rate 1 d50 1e-3 rho 2710", ["'ke'", "not a pressure compute"]),
    ("compute st all tropdem/stress pv rate v_nothere d50 1e-3 rho 2710", ["'nothere'", "'rate'", "does not exist"]),
    ("variable a atom x\ncompute st all tropdem/stress pv rate v_a d50 1e-3 rho 2710", ["'a'", "'rate'", "not equal-style"]),
    ("group one id 1\ncompute st one tropdem/stress pv rate 1 d50 1e-3 rho 2710", ["group all"]),
]


@pytest.mark.parametrize("compute,words", CASES, ids=[str(k) for k in range(len(CASES))])
def test_bad_input_names_the_keyword(tmp_path, compute, words):
    proc = run_lmp(BASE.format(atoms=OVERLAPS, compute=compute), tmp_path, check=False)
    line = error_line(proc)
    assert proc.returncode != 0 and "tropdem/stress" in line, proc.stdout[-2000:]
    for w in words:
        assert w in line, (w, line)
