"""The paper's figure look, phase colours, axis labels, and saving figures atomically.

Figures are built as bare :class:`matplotlib.figure.Figure` objects (no pyplot state); saving
PNG or PDF uses Matplotlib's non-interactive Agg / PDF canvases.
"""
from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator, Sequence

import matplotlib
from matplotlib.figure import Figure

from .atomic import atomic_output

PHASE_COLOURS = {"all": "0.1", "coarse": "#b2182b", "fine": "#2166ac"}
PHASE_LINES = {"all": "-", "coarse": "--", "fine": ":"}
RC = {
    "font.size": 8, "axes.labelsize": 8, "legend.fontsize": 7, "xtick.labelsize": 7,
    "ytick.labelsize": 7, "axes.linewidth": 0.8, "lines.linewidth": 1.2,
    "xtick.direction": "in", "ytick.direction": "in", "xtick.top": True, "ytick.right": True,
    "legend.frameon": False, "axes.grid": False, "savefig.dpi": 200, "figure.dpi": 100,
    "mathtext.default": "regular",
}
SIZE = (3.4, 2.6)   # inches: one journal column


@contextmanager
def paper_style() -> Iterator[None]:
    """Matplotlib settings for the paper-like look (restored on exit)."""
    with matplotlib.rc_context(RC):
        yield


def new_figure(ncols: int = 1, **subplot_kw) -> tuple[Figure, list]:
    """A figure with ``ncols`` panels side by side (one column wide each)."""
    fig = Figure(figsize=(SIZE[0] * ncols, SIZE[1]), layout="constrained")
    axes = fig.subplots(1, ncols, squeeze=False, **subplot_kw)[0]
    return fig, list(axes)


def save_figure(fig: Figure, base: str | os.PathLike[str],
                formats: Sequence[str] = ("png",)) -> list[Path]:
    """Write ``base.<fmt>`` for each format; each file appears only once complete."""
    written = []
    for fmt in formats:
        target = Path(f"{base}.{fmt}")
        with paper_style(), atomic_output(target) as tmp:
            fig.savefig(tmp, format=fmt)
        written.append(target)
    return written
