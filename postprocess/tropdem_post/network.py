"""Pictures of one frame: the contact-force network (paper Fig. 6) and the distribution of
normal forces per phase."""
from __future__ import annotations

from typing import Sequence

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from .contacts import ContactFrame
from .coordination import particle_index
from .figstyle import PHASE_COLOURS, PHASE_LINES, new_figure, paper_style
from .forces import normal_force_distribution
from .particles import ParticleFrame

PLANE = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}   # axis viewed along → axes drawn
AXIS = {"x": 0, "y": 1, "z": 2}
MM = 1e3    # the picture is drawn in mm


def network_segments(particles: ParticleFrame, contacts: ContactFrame, axis: str = "y",
                     slab: float | None = None, centre: float | None = None
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Segments between the centres of touching pairs, projected along ``axis``.

    Returns (segments (M, 2, 2) in m, fn (M,) in N, phase (M,)). The second end is x1 − d,
    so a pair across a periodic boundary is drawn short, next to particle 1. With ``slab``
    (m), only contacts whose midpoint lies within slab/2 of ``centre`` (m; default the box
    centre) along ``axis`` are kept.
    """
    c = contacts.select(contacts.touching & (contacts.fn > 0))
    x1 = particles.x[particle_index(particles.ids, c.id1, c)]
    x2 = x1 - c.branch
    keep = np.ones(len(c), dtype=bool)
    if slab:
        k = AXIS[axis]
        if centre is None:
            box = particles.box
            centre = (0.5 * (box.lo[k] + box.hi[k]) if box is not None
                      else float(np.mean(particles.x[:, k])))
        keep = np.abs(0.5 * (x1[:, k] + x2[:, k]) - centre) <= 0.5 * slab
    i, j = PLANE[axis]
    segments = np.stack([x1[:, [i, j]], x2[:, [i, j]]], axis=1)
    return segments[keep], c.fn[keep], c.phase[keep]


def plot_network(particles: ParticleFrame, contacts: ContactFrame, axis: str = "y",
                 slab: float | None = None, centre: float | None = None,
                 panels: Sequence[str] = ("all", "coarse", "fine"), max_width: float = 3.0) -> Figure:
    """Force network: line width ∝ fn (``max_width`` points for the largest fn of the frame),
    colour by phase; one panel per entry of ``panels`` ("all", "coarse", "fine"); axes in mm."""
    segments, fn, phase = network_segments(particles, contacts, axis, slab, centre)
    names = {1: "coarse", 2: "fine"}
    colours = np.array([PHASE_COLOURS[names[int(p)]] for p in phase], dtype=object)
    scale = max_width / fn.max() if fn.size else 0.0
    segments = segments * MM
    i, j = PLANE[axis]
    with paper_style():
        fig, axes = new_figure(len(panels))
        for ax, panel in zip(axes, panels):
            sel = np.ones(fn.size, bool) if panel == "all" else phase == {"coarse": 1, "fine": 2}[panel]
            order = np.flatnonzero(sel)[np.argsort(fn[sel])]    # strongest drawn on top
            ax.add_collection(LineCollection(segments[order], linewidths=fn[order] * scale,
                                             colors=list(colours[order]), capstyle="round"))
            if particles.box is not None:
                lo, hi = particles.box.lo * MM, particles.box.hi * MM
                ax.set_xlim(lo[i], hi[i])
                ax.set_ylim(lo[j], hi[j])
            else:
                ax.autoscale_view()
            ax.set_aspect("equal")
            ax.set_title(f"{panel} contacts (timestep {particles.timestep})")
            ax.set_xlabel(f"{'xyz'[i]} (mm)")
            ax.set_ylabel(f"{'xyz'[j]} (mm)")
    return fig


def plot_force_distribution(contacts: ContactFrame, bins: int = 40) -> Figure:
    """Probability density of fn/⟨fn⟩ for all, coarse and fine touching contacts (log scale)."""
    with paper_style():
        fig, (ax,) = new_figure()
        for phase in ("all", "coarse", "fine"):
            centres, density = normal_force_distribution(contacts.of_phase(phase), bins)
            ax.plot(centres, np.where(density > 0, density, np.nan), color=PHASE_COLOURS[phase],
                    linestyle=PHASE_LINES[phase], label=phase)
        ax.set_yscale("log")
        ax.set_xlabel(r"$f_n / \langle f_n \rangle$")
        ax.set_ylabel("Probability density")
        ax.set_title(f"timestep {contacts.timestep}")
        ax.legend()
    return fig
