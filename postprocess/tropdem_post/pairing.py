"""Walk a particle dump and a contact dump side by side, frame by frame."""
from __future__ import annotations

import itertools
from typing import Iterable, Iterator

from .contacts import ContactFrame
from .errors import InputError
from .particles import ParticleFrame


def paired_frames(particles: Iterable[ParticleFrame],
                  contacts: Iterable[ContactFrame]) -> Iterator[tuple[ParticleFrame, ContactFrame]]:
    """Yield (particle frame, contact frame) pairs; the two dumps must hold the same timesteps
    in the same order (the decks write both with one output interval)."""
    for p, c in itertools.zip_longest(particles, contacts):
        if c is None:
            raise InputError(p.path, "no contact frame for this timestep "
                             f"({p.timestep}): the contact dump ends earlier",
                             frame=p.index, line=p.line + 1)
        if p is None:
            raise InputError(c.path, f"no particle frame for timestep {c.timestep}: "
                             "the particle dump ends earlier", frame=c.index, line=c.line + 1)
        if p.timestep != c.timestep:
            raise InputError(c.path, f"timestep {c.timestep} does not match timestep "
                             f"{p.timestep} of particle frame {p.index} in {p.path}",
                             frame=c.index, line=c.line + 1)
        yield p, c
