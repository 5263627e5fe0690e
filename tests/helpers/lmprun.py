"""Run LAMMPS inputs with the project's ``lmp`` and read what they write (test helpers)."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from tropdem_plugin.launch import lammps_command
from tropdem_post.dumpfile import iter_raw_frames

BIN = Path(sys.executable).parent
# the project's engine (the wheel's lmp and MPICH) unless another one is named, as
# scripts/engine_check.sh does for a LAMMPS built from source with Open MPI
LMP = Path(os.environ.get("TROPDEM_LMP") or BIN / "lmp")
MPIRUN = Path(os.environ.get("TROPDEM_MPIRUN") or BIN / "mpirun")
# the tests run on another engine than the wheel's
OTHER_ENGINE = bool(os.environ.get("TROPDEM_LMP"))


def wheel_only(what: str):
    """Marker of a test about the wheel's own engine (its launcher, its MPICH): skipped under
    another engine, saying so."""
    import pytest

    return pytest.mark.skipif(OTHER_ENGINE, reason=f"about the wheel's {what}; this run's "
                              f"engine is TROPDEM_LMP={os.environ.get('TROPDEM_LMP')}")


def engine_env(base: dict) -> dict:
    """The environment for ``lmp``: ``base`` as it is for the wheel's lmp (its launcher sets
    the plugin path itself). For an lmp named by TROPDEM_LMP: its plugin directory
    TROPDEM_PLUGIN_PATH only (importing the wheel's ``lammps`` module puts the wheel's plugin,
    built for another LAMMPS, on os.environ's LAMMPS_PLUGIN_PATH), its LD_LIBRARY_PATH and
    the OMPI_* settings of its MPI."""
    if not os.environ.get("TROPDEM_LMP"):
        return base
    env = dict(base, LAMMPS_PLUGIN_PATH=os.environ.get("TROPDEM_PLUGIN_PATH", ""))
    for k, v in os.environ.items():
        if k == "LD_LIBRARY_PATH" or k.startswith("OMPI_"):
            env[k] = v
    return env


def lmp_command(args: list, nprocs: int = 1) -> list[str]:
    """The project's one launcher (tropdem_plugin.launch) on the engine of LMP / MPIRUN."""
    cmd = lammps_command(args, 1, binary=LMP)
    return [str(MPIRUN), "-np", str(nprocs)] + cmd if nprocs > 1 else cmd


class LammpsFailed(AssertionError):
    """LAMMPS exited non-zero; the message carries its ERROR line and the output tail."""


def run_lmp(script: str, cwd: Path, nprocs: int = 1, variables: dict | None = None,
            check: bool = True, timeout: float = 600, name: str = "in.test") -> subprocess.CompletedProcess:
    """Write ``script`` to ``cwd/name`` and run it on ``nprocs`` MPI ranks.

    Returns the completed process (stdout and stderr merged in ``stdout``). With ``check``,
    a non-zero exit raises :class:`LammpsFailed` quoting the ERROR line.
    """
    cwd = Path(cwd)
    cwd.mkdir(parents=True, exist_ok=True)
    (cwd / name).write_text(script)
    args = ["-in", name, "-log", "log.lammps", "-nocite"]
    for k, v in (variables or {}).items():
        args += ["-var", str(k), str(v)]
    cmd = lmp_command(args, nprocs)
    env = engine_env(dict(os.environ, OMP_NUM_THREADS="1"))
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout, env=env)
    if check and proc.returncode != 0:
        errors = [ln for ln in proc.stdout.splitlines() if "ERROR" in ln]
        raise LammpsFailed(f"lmp exited {proc.returncode}: {errors[:3]}\n{proc.stdout[-3000:]}")
    return proc


def error_line(proc: subprocess.CompletedProcess) -> str:
    """The first ``ERROR`` line LAMMPS printed ('' if none)."""
    for ln in proc.stdout.splitlines():
        if "ERROR" in ln:
            return ln
    return ""


def read_local_dump(path: Path) -> list[tuple[int, dict[str, np.ndarray]]]:
    """All frames of a LAMMPS ``dump local`` text file: [(timestep, {column: values})] (read
    by tropdem_post's dump reader)."""
    frames = []
    for raw in iter_raw_frames(str(path)):
        assert raw.item == "ENTRIES", f"{path}: frame {raw.index} is not a dump local frame"
        frames.append((raw.timestep, {c: raw.data[:, m] for m, c in enumerate(raw.columns)}))
    return frames


def read_atom_dump(path: Path) -> list[tuple[int, dict[str, np.ndarray]]]:
    """All frames of a ``dump custom`` text file, rows sorted by atom id (read by
    tropdem_post's dump reader)."""
    frames = []
    for raw in iter_raw_frames(str(path)):
        assert raw.item == "ATOMS", f"{path}: frame {raw.index} is not a dump custom frame"
        names = list(raw.columns)
        order = np.argsort(raw.data[:, names.index("id")]) if "id" in names else slice(None)
        data = raw.data[order]
        frames.append((raw.timestep, {c: data[:, m] for m, c in enumerate(names)}))
    return frames


def thermo_table(proc_or_log, columns: list[str] | None = None) -> dict[str, np.ndarray]:
    """Thermo output of the last run section of a LAMMPS log (via lammps.formats.LogFile)."""
    from lammps.formats import LogFile

    path = proc_or_log
    log = LogFile(str(path))
    run = log.runs[-1]
    return {k: np.asarray(v, dtype=float) for k, v in run.items() if columns is None or k in columns}
