"""The one exception the post-processor raises for bad input.

Every reader problem is reported as ``<file>: frame <k> (line <n>): <what>`` so a user can open
the file at the right place; frames are counted from 0, lines from 1.
"""
from __future__ import annotations

from os import PathLike


class InputError(Exception):
    """Bad or inconsistent input; ``str()`` gives the one-line message the CLI prints."""

    def __init__(self, path: str | PathLike[str] | None, what: str, *,
                 frame: int | None = None, line: int | None = None) -> None:
        self.path = None if path is None else str(path)
        self.what = what
        self.frame = frame
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        where = []
        if self.frame is not None:
            where.append(f"frame {self.frame}")
        if self.line is not None:
            where.append(f"(line {self.line})")
        head = ": ".join(p for p in (self.path, " ".join(where)) if p)
        return f"{head}: {self.what}" if head else self.what
