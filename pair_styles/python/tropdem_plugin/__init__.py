"""Locates the tropdem LAMMPS plugin installed with this package.

The PyPI ``lmp`` launcher calls every entry point of the group ``lammps.plugins`` and puts the
directories they return on ``LAMMPS_PLUGIN_PATH``; LAMMPS then loads each ``*plugin.so`` there.
"""
from pathlib import Path

PLUGIN_NAME = "tropdemplugin.so"


def plugin_dir() -> str:
    """Directory that holds ``tropdemplugin.so``."""
    return str(Path(__file__).resolve().parent)


def plugin_path() -> str:
    """Full path of the plugin shared object (for ``plugin load`` in other launchers)."""
    return str(Path(plugin_dir()) / PLUGIN_NAME)
