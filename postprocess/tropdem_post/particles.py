"""Particle frames from ``dump custom`` files (positions and radii in m)."""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Iterator

import numpy as np

from .box import Box
from .columns import ColumnMap, as_ids, named_columns, require
from .dumpfile import RawFrame, iter_raw_frames

NEEDED = ("id", "type", "radius", "x", "y", "z")
ALIASES = {"xu": "x", "yu": "y", "zu": "z"}   # unwrapped coordinates serve as well
WRITER = "the deck's 'dump <ID> all custom <N> <file> id type radius x y z' line writes them"


@dataclass(frozen=True)
class ParticleFrame:
    """Particles of one frame: ``ids`` (N,), ``types`` (N,), ``radius`` (N,) m,
    ``x`` (N, 3) m; other dumped columns (``mass`` kg, ``vx`` m/s, ``fx`` N, …) in ``extra``."""

    path: str
    index: int              # frame number within its file, from 0
    line: int               # line of its ITEM: TIMESTEP (0: built in memory)
    timestep: int
    box: Box | None
    ids: np.ndarray
    types: np.ndarray
    radius: np.ndarray
    x: np.ndarray
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def solid_volume(self) -> float:
        """Σ 4/3 π R³ (m³)."""
        return float(4.0 / 3.0 * np.pi * np.sum(self.radius ** 3))


def particle_frame(raw: RawFrame, columns: ColumnMap = None) -> ParticleFrame:
    """Interpret one raw ``dump custom`` frame (``diameter`` is accepted for ``radius``)."""
    if raw.item != "ATOMS":
        raise raw.fail("this is a 'dump local' frame (ITEM: ENTRIES); expected a particle "
                       "'dump custom' (ITEM: ATOMS)")
    cols = named_columns(raw, columns, ALIASES)
    if "radius" not in cols and "diameter" in cols:
        cols["radius"] = 0.5 * cols["diameter"]
    require(raw, cols, NEEDED, WRITER)
    ids = as_ids(raw, cols["id"], "id")
    if np.unique(ids).size != ids.size:
        raise raw.fail("duplicate particle id")
    extra = {k: v for k, v in cols.items() if k not in NEEDED}
    return ParticleFrame(path=raw.path, index=raw.index, line=raw.line, timestep=raw.timestep,
                         box=raw.box, ids=ids, types=as_ids(raw, cols["type"], "type"),
                         radius=cols["radius"], x=np.column_stack([cols["x"], cols["y"], cols["z"]]),
                         extra=extra)


def read_particles(pattern: str | os.PathLike[str],
                   columns: ColumnMap = None) -> Iterator[ParticleFrame]:
    """Stream the particle frames of a dump file or ``*`` pattern."""
    for raw in iter_raw_frames(pattern):
        yield particle_frame(raw, columns)


def particles_from_arrays(ids: np.ndarray, radius: np.ndarray, x: np.ndarray, *,
                          types: np.ndarray | None = None, timestep: int = 0, box: Box | None = None,
                          path: str = "<memory>") -> ParticleFrame:
    """A particle frame from arrays (radius in m, x (N, 3) in m)."""
    ids = np.asarray(ids, dtype=np.int64)
    return ParticleFrame(path=path, index=0, line=0, timestep=timestep, box=box, ids=ids,
                         types=np.ones_like(ids) if types is None else np.asarray(types, dtype=np.int64),
                         radius=np.asarray(radius, dtype=float),
                         x=np.asarray(x, dtype=float).reshape(-1, 3))
