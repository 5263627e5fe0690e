"""Contact frames from ``dump local`` files of the pair's per-contact values.

Rows with phase 0 (pair within the cutoff, no interaction) are dropped on reading. Forces and
moments act on particle 1; the branch vector is x1 − x2 (minimum image); all SI (N, m, N·m).
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field, fields, replace
from typing import Iterator

import numpy as np

from .box import Box
from .columns import ColumnMap, as_ids, named_columns, require
from .dumpfile import RawFrame, iter_raw_frames

COARSE, FINE = 1, 2
PHASES = {"coarse": COARSE, "fine": FINE}
NEEDED = ("id1", "id2", "phase", "gap", "fn", "fx", "fy", "fz", "dx", "dy", "dz")
OPTIONAL = ("fa", "ftx", "fty", "ftz", "ft", "mrx", "mry", "mrz", "mr", "slide", "rslip")
WRITER = ("the deck's 'dump <ID> all local <N> <file> ...' line writes them (name them with "
          "dump_modify colname, or map raw c_X[N] names with --contact-columns)")


@dataclass(frozen=True)
class ContactFrame:
    """Interacting pairs of one frame.

    ``id1``/``id2`` particle IDs, ``phase`` 1 coarse / 2 fine, ``gap`` g = d − R1 − R2 (m,
    negative = overlap), ``fn`` linear normal force (N), ``force`` (M, 3) total force on
    particle 1 (N), ``branch`` (M, 3) x1 − x2 (m); the optional columns in ``extra``.
    """

    path: str
    index: int              # frame number within its file, from 0
    line: int               # line of its ITEM: TIMESTEP (0: built in memory)
    timestep: int
    box: Box | None
    id1: np.ndarray
    id2: np.ndarray
    phase: np.ndarray
    gap: np.ndarray
    fn: np.ndarray
    force: np.ndarray
    branch: np.ndarray
    extra: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.id1.size)

    @property
    def touching(self) -> np.ndarray:
        """Surfaces overlap (g < 0). A fine contact with 0 < g < D0 carries attraction only
        and is not touching."""
        return self.gap < 0.0

    @property
    def normals(self) -> np.ndarray:
        """Unit normals n = d/|d| (M, 3), from particle 2 towards particle 1."""
        return self.branch / np.linalg.norm(self.branch, axis=1, keepdims=True)

    def select(self, mask: np.ndarray) -> "ContactFrame":
        """The contacts where ``mask`` is true (every per-contact array is filtered)."""
        per_contact = {f.name: getattr(self, f.name)[mask] for f in fields(self)
                       if isinstance(getattr(self, f.name), np.ndarray)}
        return replace(self, extra={k: v[mask] for k, v in self.extra.items()}, **per_contact)

    def of_phase(self, phase: str) -> "ContactFrame":
        """Contacts of ``phase`` ("coarse", "fine" or "all")."""
        return self if phase == "all" else self.select(self.phase == PHASES[phase])


def contact_frame(raw: RawFrame, columns: ColumnMap = None) -> ContactFrame:
    """Interpret one raw ``dump local`` frame, dropping phase-0 rows."""
    if raw.item != "ENTRIES":
        raise raw.fail("this is a 'dump custom' frame (ITEM: ATOMS); expected a contact "
                       "'dump local' (ITEM: ENTRIES)")
    cols = named_columns(raw, columns, {})
    require(raw, cols, NEEDED, WRITER)
    phase = as_ids(raw, cols["phase"], "phase")
    bad = np.flatnonzero((phase < 0) | (phase > 2))
    if bad.size:
        raise raw.fail(f"phase {phase[bad[0]]} is not 0, 1 or 2", raw.data_line + 1 + int(bad[0]))
    keep = phase != 0
    def vec(a: str, b: str, c: str) -> np.ndarray:
        return np.column_stack([cols[a], cols[b], cols[c]])[keep]
    return ContactFrame(path=raw.path, index=raw.index, line=raw.line, timestep=raw.timestep,
                        box=raw.box, id1=as_ids(raw, cols["id1"], "id1")[keep],
                        id2=as_ids(raw, cols["id2"], "id2")[keep], phase=phase[keep].astype(np.int8),
                        gap=cols["gap"][keep], fn=cols["fn"][keep], force=vec("fx", "fy", "fz"),
                        branch=vec("dx", "dy", "dz"),
                        extra={k: v[keep] for k, v in cols.items() if k not in NEEDED})


def read_contacts(pattern: str | os.PathLike[str],
                  columns: ColumnMap = None) -> Iterator[ContactFrame]:
    """Stream the contact frames of a dump local file or ``*`` pattern."""
    for raw in iter_raw_frames(pattern):
        yield contact_frame(raw, columns)


def contacts_from_arrays(id1: np.ndarray, id2: np.ndarray, phase: np.ndarray, gap: np.ndarray,
                         fn: np.ndarray, force: np.ndarray, branch: np.ndarray, *,
                         timestep: int = 0, box: Box | None = None,
                         extra: dict[str, np.ndarray] | None = None,
                         path: str = "<memory>") -> ContactFrame:
    """A contact frame from arrays (e.g. a test's hand-made set, or ``compute pair/local``
    values taken through the LAMMPS Python API); scalars are broadcast to every contact and
    phase-0 rows are dropped as on reading."""
    m = np.asarray(id1).size

    def arr(a, dtype=float, shape: tuple[int, ...] = ()) -> np.ndarray:
        return np.broadcast_to(np.asarray(a, dtype=dtype), (m, *shape))[keep].copy()

    keep = np.broadcast_to(np.asarray(phase), (m,)) != 0
    return ContactFrame(path=path, index=0, line=0, timestep=timestep, box=box,
                        id1=arr(id1, np.int64), id2=arr(id2, np.int64), phase=arr(phase, np.int8),
                        gap=arr(gap), fn=arr(fn), force=arr(force, shape=(3,)),
                        branch=arr(branch, shape=(3,)),
                        extra={k: arr(v) for k, v in (extra or {}).items()})
