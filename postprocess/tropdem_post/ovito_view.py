"""A run folder in OVITO (``pip install ovito``, or the optional extra ``.[ovito]``): the
particle dumps as particles (OVITO maps the decks' ``id type radius x y z vx vy vz fx fy fz``
to Particle Identifier, Particle Type, Radius, Position, Velocity, Force by itself) and the
contact dumps as bonds (``id1 id2`` → the bond's Particle Identifiers, every other column a
bond property of its own name), each bond coloured by its phase (coarse red, fine blue).

    from tropdem_post.ovito_view import open_run
    pipeline = open_run("runs/triaxial_drained")
    data = pipeline.compute(pipeline.source.num_frames - 1)
    data.particles.bonds["fn"]          # normal force of each contact, N

OVITO itself is not a dependency of tropdem; this module imports it when called.
"""
from __future__ import annotations

import os

import numpy as np
from matplotlib.colors import to_rgb

from .dumpfile import expand, open_text
from .errors import InputError
from .figstyle import PHASE_COLOURS
from .runfolder import open_run as open_folder

# contact dump column → OVITO bond property (the others keep their names)
BOND_PROPERTIES = {"id1": "Particle Identifiers.1", "id2": "Particle Identifiers.2"}
PHASE_RGB = {1: to_rgb(PHASE_COLOURS["coarse"]), 2: to_rgb(PHASE_COLOURS["fine"])}


def _ovito():
    try:
        import ovito  # noqa: F401
        from ovito.io import import_file
        from ovito.modifiers import (DeleteSelectedModifier, ExpressionSelectionModifier,
                                     LoadTrajectoryModifier)
    except ImportError as exc:
        raise InputError(None, f"OVITO's Python module is not installed ({exc}): pip install "
                         "ovito==3.17.2 (or pip install '.[ovito]' in the repository)") from None
    return import_file, LoadTrajectoryModifier, ExpressionSelectionModifier, DeleteSelectedModifier


def contact_columns(pattern: str | os.PathLike[str]) -> list[str]:
    """OVITO's column mapping of a contact dump (``dump local``), from its header line."""
    first = expand(pattern)[0]
    with open_text(first) as fh:
        for line in fh:
            if line.startswith("ITEM: ENTRIES"):
                names = line.split()[2:]
                break
        else:
            raise InputError(first, "no 'ITEM: ENTRIES' line: not a contact dump (dump local)")
    missing = [c for c in BOND_PROPERTIES if c not in names]
    if missing:
        raise InputError(first, f"no column {' '.join(missing)}: the contact dump needs the "
                         "particle ids of each pair (cnames in decks/common/system.in)")
    return [BOND_PROPERTIES.get(n, n) for n in names]


def _colour_bonds(frame, data) -> None:
    """OVITO modifier function: each bond's Color from its phase (1 coarse, 2 fine)."""
    bonds = data.particles_.bonds_
    if bonds is None or "phase" not in bonds:
        return
    phase = np.asarray(bonds["phase"])
    colour = np.array([PHASE_RGB.get(int(p), (0.5, 0.5, 0.5)) for p in phase]).reshape(-1, 3)
    bonds.create_property("Color", data=colour)


def open_run(folder: str | os.PathLike[str], colour_by_phase: bool = True):
    """An OVITO pipeline of the run folder: particles from ``particles.*.dump``, contacts as
    bonds from ``contacts.*.dump`` (one frame per dump step; phase-0 rows, pairs within the
    cutoff that do not interact, removed), bonds coloured by phase."""
    import_file, LoadTrajectoryModifier, Select, Delete = _ovito()
    run = open_folder(folder)
    if not run.particles:
        raise InputError(run.folder, "no particles.*.dump in this run folder")
    pipeline = import_file(str(run.particles))
    if run.contacts:
        contacts = LoadTrajectoryModifier()
        pipeline.modifiers.append(contacts)
        contacts.source.load(str(run.contacts), columns=contact_columns(run.contacts))
        # rows of phase 0 (within the cutoff, no interaction) are not contacts
        pipeline.modifiers.append(Select(operate_on="bonds", expression="phase == 0"))
        pipeline.modifiers.append(Delete(operate_on={"bonds"}))
        if colour_by_phase:
            pipeline.modifiers.append(_colour_bonds)
    return pipeline


__all__ = ["BOND_PROPERTIES", "contact_columns", "open_run"]
