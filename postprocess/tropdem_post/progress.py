"""Progress bar for multi-frame jobs: tqdm when installed and stderr is a terminal."""
from __future__ import annotations

from typing import Iterable, Iterator, TypeVar

T = TypeVar("T")


def progress(items: Iterable[T], desc: str, total: int | None = None,
             enabled: bool = True) -> Iterable[T] | Iterator[T]:
    """Wrap ``items`` in a tqdm bar (counted in frames); a no-op without tqdm or a terminal."""
    if not enabled:
        return items
    try:
        from tqdm import tqdm
    except ImportError:      # tqdm is optional: the job runs the same without a bar
        return items
    return tqdm(items, desc=desc, total=total, unit="frame", disable=None, leave=False)
