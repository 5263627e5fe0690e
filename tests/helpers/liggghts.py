"""LIGGGHTS 3.8 (Debian's ``liggghts``) as an independent reference engine for the coarse law.

``pair gran model hooke/stiffness tangential history rolling_friction epsd2`` with per type
pair k_n = k_t = K_n (Eq. 2 for the radii of that type pair), zero tangential damping and the
same mu and mu_r is tropdem's ``phase coarse`` law: linear normal spring, incremental shear
spring K_s capped at mu f_n, rolling spring K_s R_m^2 (epsd2: k_t r_eff^2, r_eff = R_i R_j /
(R_i + R_j)) capped at mu_r f_n R_m, levers R - delta/2 for the contact velocity and the shear
torque. Known differences, all second order in the rotation of the contact plane during a
step, or only in the first force call:

* LIGGGHTS keeps the shear *displacement* and projects it onto the new tangent plane each
  step (its length shrinks by ~theta^2/2); tropdem rotates the shear force, keeping its length;
* LIGGGHTS does not turn the stored rolling torque with the contact normal; tropdem does;
* epsd2 adds the spring increment k_r (omega_i - omega_j)_t dt to the rolling torque in *every*
  force call and stores the sum only when the history is updated. In the setup force call of
  a ``run`` (``shearupdate`` off, as in LAMMPS) the increment is still applied, not stored, so
  the step-0 torque of a contact whose spheres spin relative to each other is k_r w_rel dt in
  LIGGGHTS and zero in tropdem (and LAMMPS' pair granular): the step-0 angular accelerations
  differ and the trajectories of a packing with initial spins part from the first step;
* with a normal dashpot LIGGGHTS caps the shear force and rolling torque with the total normal
  force (spring + dashpot), tropdem with the spring part only.

So the two-sphere cases start without relative spin (prescribed motions) and agree step by
step to round-off; a packing agrees macroscopically (stress-strain), not atom by atom.
"""
from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

LIGGGHTS = os.environ.get("TROPDEM_LIGGGHTS") or shutil.which("liggghts")
SKIP_REASON = ("LIGGGHTS not installed (Debian: apt-get install liggghts; or point "
               "TROPDEM_LIGGGHTS at its binary)")
needs_liggghts = pytest.mark.skipif(not LIGGGHTS, reason=SKIP_REASON)


def matrix(values: dict[tuple[int, int], float], ntypes: int) -> str:
    """``peratomtypepair`` values of a symmetric per type pair property, row by row."""
    out = []
    for i in range(1, ntypes + 1):
        for j in range(1, ntypes + 1):
            out.append(repr(float(values[(min(i, j), max(i, j))])))
    return " ".join(out)


def coarse_pair(kn: dict[tuple[int, int], float], ntypes: int, mu: float, mur: float,
                gamman: dict[tuple[int, int], float] | None = None) -> str:
    """LIGGGHTS pair lines for the coarse law: k_n = k_t = ``kn[(i, j)]`` (N/m), normal
    damping ``gamman`` (1/s, multiplied by the effective mass: F = -m_eff gamman v_n), no
    tangential damping."""
    zero = {k: 0.0 for k in kn}
    same = lambda v: {k: v for k in kn}   # noqa: E731
    return f"""
fix pkn all property/global kn peratomtypepair {ntypes} {matrix(kn, ntypes)}
fix pkt all property/global kt peratomtypepair {ntypes} {matrix(kn, ntypes)}
fix pgn all property/global gamman peratomtypepair {ntypes} {matrix(gamman or zero, ntypes)}
fix pgt all property/global gammat peratomtypepair {ntypes} {matrix(zero, ntypes)}
fix pmu all property/global coefficientFriction peratomtypepair {ntypes} {matrix(same(mu), ntypes)}
fix pmr all property/global coefficientRollingFriction peratomtypepair {ntypes} {matrix(same(mur), ntypes)}
pair_style gran model hooke/stiffness tangential history rolling_friction epsd2 tangential_damping off
pair_coeff * *
"""


def run_liggghts(script: str, cwd: Path, name: str = "in.liggghts",
                 timeout: float = 600) -> subprocess.CompletedProcess:
    """Write ``script`` to ``cwd/name`` and run LIGGGHTS on it (one process); a failure
    quotes its ERROR line."""
    cwd = Path(cwd)
    cwd.mkdir(parents=True, exist_ok=True)
    (cwd / name).write_text(script)
    cmd = [LIGGGHTS, "-in", name, "-log", "log.liggghts"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout, env=env)
    errors = [ln for ln in proc.stdout.splitlines() if "ERROR" in ln]
    if proc.returncode != 0 or errors:
        raise AssertionError(f"liggghts exited {proc.returncode}: {errors[:3]}\n"
                             f"{proc.stdout[-3000:]}")
    return proc


# dump_modify of LIGGGHTS 3.8 takes one format string for the whole line
ATOM_COLUMNS = "id x y z vx vy vz fx fy fz tqx tqy tqz"
ATOM_FORMAT = "%d" + " %.17g" * 12
