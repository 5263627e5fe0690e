"""The LAMMPS executable of the wheel, started in place of the launcher process.

The PyPI wheel's ``lmp`` is a Python script that starts the real binary as a *child* process
and waits for it: a signal sent to the process the user started (``kill PID``, or ``mpirun``
passing SIGTERM on to its ranks) ends the Python wrapper and leaves the simulation running,
orphaned. :func:`exec_lmp` sets up the same environment as the wrapper (MPI library path,
LAMMPS_PLUGIN_PATH from every ``lammps.plugins`` entry point) and then *replaces* the current
process with the binary (``os.execv``): same process id, so every signal reaches LAMMPS, and
LAMMPS' exit status is the command's.

Used by the ``tropdem-lmp`` console script and, through the plugin's entry point, by the
wheel's own ``lmp`` (see :func:`tropdem_plugin.plugin_dir`). ``TROPDEM_LMP_NO_EXEC=1`` keeps the
wheel's behaviour.
"""
from __future__ import annotations

import os
import subprocess
import sys
from importlib import metadata
from pathlib import Path


def lammps_binary() -> Path:
    """The wheel's LAMMPS executable (``lammps/lmp``), not the Python launcher."""
    import importlib.util

    spec = importlib.util.find_spec("lammps")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("tropdem-lmp: the LAMMPS wheel (package lammps) is not installed")
    return Path(list(spec.submodule_search_locations)[0]) / ("lmp.exe" if os.name == "nt" else "lmp")


def _mpi_library_dir() -> str:
    """The MPICH wheel's library folder ('' if not found)."""
    try:
        return str([p for p in metadata.files("mpich") if "libmpi.so" in str(p)][0].locate().parent)
    except Exception:
        return ""


def _entry_point_plugin_dirs() -> list[str]:
    """The folder of every ``lammps.plugins`` entry point."""
    from . import plugin_folder

    dirs = []
    for ep in metadata.entry_points(group="lammps.plugins"):
        dirs.append(plugin_folder() if ep.value.startswith("tropdem_plugin:") else ep.load()())
    return dirs


def binary_env(env: dict[str, str] | None = None, plugin_dir: str | None = None) -> dict[str, str]:
    """The environment the LAMMPS binary needs, as the wheel's launcher sets it up: ``env``
    (default: this process') with the MPICH wheel's library folder on LD_LIBRARY_PATH and
    LAMMPS_PLUGIN_PATH set to ``plugin_dir`` (only that folder: e.g. another build of the
    plugin) or, without it, to the folder of every ``lammps.plugins`` entry point followed by
    the old value."""
    env = dict(os.environ if env is None else env)
    lib = _mpi_library_dir()
    if lib:
        old = env.get("LD_LIBRARY_PATH", "")
        parts = old.split(":") if old else []
        if lib not in parts:
            env["LD_LIBRARY_PATH"] = ":".join(parts + [lib])
    if plugin_dir is not None:
        env["LAMMPS_PLUGIN_PATH"] = plugin_dir
        return env
    dirs = _entry_point_plugin_dirs()
    old = env.get("LAMMPS_PLUGIN_PATH", "")
    if old:
        dirs += [d for d in old.split(":") if d not in dirs]
    if dirs:
        env["LAMMPS_PLUGIN_PATH"] = ":".join(dirs)
    return env


def lammps_command(args: list[str], nprocs: int = 1, bin_dir: str | os.PathLike[str] | None = None,
                   binary: str | os.PathLike[str] | None = None) -> list[str]:
    """The command line that runs LAMMPS on ``args`` on ``nprocs`` MPI ranks: ``lmp`` of
    ``bin_dir`` (default: the folder of this Python, i.e. the venv's ``bin``) or ``binary``,
    under that folder's ``mpirun -np N`` when ``nprocs`` > 1. The one launcher of the demo,
    the benchmarks and the tests."""
    folder = Path(bin_dir) if bin_dir is not None else Path(sys.executable).parent
    cmd = [str(binary if binary is not None else folder / "lmp"), *map(str, args)]
    if nprocs > 1:
        cmd = [str(folder / "mpirun"), "-np", str(nprocs)] + cmd
    return cmd


def _git(folder: Path, *args: str) -> str:
    """Output of git in ``folder`` ('' if git or the repository is missing)."""
    try:
        return subprocess.run(["git", "-C", str(folder), *args], capture_output=True, text=True,
                              timeout=10).stdout.strip() if folder.is_dir() else ""
    except (OSError, subprocess.SubprocessError):
        return ""


def input_commit(args: list[str]) -> str:
    """The commit of the repository holding the input deck (``-in FILE`` / ``-i FILE``):
    ``<short hash>``, ``+dirty`` appended if files of the decks or the plugin are modified
    (tracked files only; run outputs elsewhere do not count), '' outside a git checkout or
    without ``-in``. What ``tropdem_json`` records as ``tropdem_commit``."""
    deck = next((args[i + 1] for i, a in enumerate(args[:-1]) if a in ("-in", "-i")), None)
    if deck is None:
        return ""
    folder = Path(deck).resolve().parent
    head = _git(folder, "rev-parse", "--short=12", "HEAD")
    if not head:
        return ""
    top = Path(_git(folder, "rev-parse", "--show-toplevel") or folder)
    dirty = _git(top, "status", "--porcelain", "--untracked-files=no", "--",
                 "decks", "pair_styles")
    return head + ("+dirty" if dirty else "")


def exec_lmp(args: list[str]) -> None:
    """Replace this process with the LAMMPS binary run on ``args`` (never returns). The
    deck's commit goes to the run's summaries through TROPDEM_COMMIT (unless already set)."""
    binary = lammps_binary()
    os.environ.update(binary_env())
    if "TROPDEM_COMMIT" not in os.environ:
        commit = input_commit(list(args))
        if commit:
            os.environ["TROPDEM_COMMIT"] = commit
    sys.stdout.flush()
    sys.stderr.flush()
    os.execv(str(binary), [str(binary)] + list(args))


def main() -> None:
    """Console script ``tropdem-lmp``: LAMMPS with the tropdem plugin, in this process."""
    exec_lmp(sys.argv[1:])


def under_wheel_launcher() -> bool:
    """True while the wheel's ``lmp`` script is importing ``lammps.executable`` (which calls
    the plugin entry points before it starts the binary as a child)."""
    if os.environ.get("TROPDEM_LMP_NO_EXEC") == "1":
        return False
    main_file = getattr(sys.modules.get("__main__"), "__file__", None) or ""
    return ("lammps.executable" in sys.modules and Path(main_file).name in ("lmp", "lmp.exe")
            and Path(sys.argv[0]).name in ("lmp", "lmp.exe"))
