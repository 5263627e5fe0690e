"""Map a dump's column names onto the names the post-processor uses.

Decks name their columns with ``dump_modify colname``; a dump written without it has raw names
such as ``c_pl[3]``, which a caller maps either by name (``{"c_pl[3]": "gap"}``) or by
position (a list of names, one per column, ``"-"`` to skip one).
"""
from __future__ import annotations

from typing import Mapping, Sequence, Union

import numpy as np

from .dumpfile import RawFrame

ColumnMap = Union[Mapping[str, str], Sequence[str], None]


def parse_column_map(text: str | None) -> ColumnMap:
    """Parse the CLI form: ``raw=name,raw=name`` (by name) or ``name,name,-,name`` (by position)."""
    if not text:
        return None
    items = [t.strip() for t in text.split(",")]
    if all("=" in t for t in items):
        return dict(t.split("=", 1) for t in items)
    return items


def named_columns(raw: RawFrame, mapping: ColumnMap,
                  aliases: Mapping[str, str]) -> dict[str, np.ndarray]:
    """Columns of ``raw`` by canonical name: mapping first, then aliases, then the name as is."""
    if mapping is None:
        names = list(raw.columns)
    elif isinstance(mapping, Mapping):
        names = [mapping.get(c, c) for c in raw.columns]
    else:
        if len(mapping) != len(raw.columns):
            raise raw.fail(f"column map names {len(mapping)} columns, the dump has "
                           f"{len(raw.columns)}: {' '.join(raw.columns)}")
        names = list(mapping)
    names = [aliases.get(n, n) for n in names]
    return {n: raw.data[:, k] for k, n in enumerate(names) if n not in ("-", "")}


def require(raw: RawFrame, cols: Mapping[str, np.ndarray], needed: Sequence[str], writer: str) -> None:
    """Fail with the list of needed columns and the deck line that writes them."""
    missing = [n for n in needed if n not in cols]
    if missing:
        raise raw.fail(f"missing columns {', '.join(missing)}; needed: {' '.join(needed)} "
                       f"(found: {' '.join(raw.columns)}); {writer}")


def as_ids(raw: RawFrame, values: np.ndarray, name: str) -> np.ndarray:
    """Integer IDs; a fractional value points at its row."""
    ids = values.astype(np.int64)
    bad = np.flatnonzero(ids != values)
    if bad.size:
        raise raw.fail(f"column {name} holds a non-integer value", raw.data_line + 1 + int(bad[0]))
    return ids
