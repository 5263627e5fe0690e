"""Synthetic run folders in the decks' output format (thermo.txt, particles/contacts.<step>.dump,
summary.json, log.lammps) for each test kind, with closed-form thermo series (test helpers)."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .layouts import CONTACT_DUMP_COLUMNS

THERMO_COLS = ("step time ea ev sxx syy szz p q e inum ex ey nc nf ngap nreg zm zmc zmf a ac af "
               "k0 cycle")
CONTACT_COLS = " ".join(CONTACT_DUMP_COLUMNS)
R, S0 = 1e-3, 1.98e-3            # radius, lattice spacing (m): neighbours overlap by 0.04 mm
DUMP_STEPS = (0, 100, 200, 300)
THERMO_STEPS = np.arange(0, 325, 25)
P0 = 100e3
DECK_NAMES = {"drained": "triaxial_drained", "undrained": "triaxial_undrained",
              "cyclic": "cyclic", "oedometer": "oedometer"}
N_PARTICLES = 27
SOLID_VOLUME = N_PARTICLES * 4 / 3 * np.pi * R ** 3


def lattice(k):
    """3×3×3 spheres, z squeezed by 1 % per frame; bonds along x coarse (2 N), along z fine
    (3 + k N), along y fine attraction-only pairs (spacing 2.1 R), one phase-0 row."""
    ijk = np.array(np.meshgrid(range(3), range(3), range(3), indexing="ij")).reshape(3, -1).T
    x = ijk * [S0, 2.1 * R, S0 * (1 - 0.01 * k)]
    rows = []
    for axis, (phase, fn) in enumerate([(1, 2.0), (2, 0.0), (2, 3.0 + k)]):
        for a in np.flatnonzero(ijk[:, axis] < 2):
            b = int(np.flatnonzero((ijk == ijk[a] + np.eye(3, dtype=int)[axis]).all(axis=1))[0])
            d = x[b] - x[a]
            gap = np.linalg.norm(d) - 2 * R
            f = fn * d / np.linalg.norm(d)
            rows.append([b + 1, a + 1, phase, gap, fn, 0.5 if fn == 0 else 0, 0, 0, 0, 0,
                         0, 0, 0, 0, 0, 0, *f, *d])
    rows.append([1, 27, 0, 5e-3] + [0] * 18)
    return x, np.array(rows, dtype=float)


def write_dumps(folder, steps=DUMP_STEPS):
    head = ("ITEM: TIMESTEP\n{}\nITEM: NUMBER OF {}\n{}\nITEM: BOX BOUNDS mm mm mm\n"
            "-1e-3 5e-3\n-1e-3 5.2e-3\n-1e-3 5e-3\n")
    for k, step in enumerate(steps):
        x, rows = lattice(k)
        with open(folder / f"particles.{step}.dump", "w") as fh:
            fh.write(head.format(step, "ATOMS", len(x)) +
                     "ITEM: ATOMS id type radius x y z vx vy vz fx fy fz\n")
            for i, xi in enumerate(x):
                fh.write(f"{i + 1} {1 + i % 4} {R!r} " + " ".join(repr(float(v)) for v in xi)
                         + " 0 0 0 0 0 0\n")
        with open(folder / f"contacts.{step}.dump", "w") as fh:
            fh.write(head.format(step, "ENTRIES", len(rows)) + f"ITEM: ENTRIES {CONTACT_COLS}\n")
            fh.writelines(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)


def series(test, scale=1.0):
    """Closed-form thermo columns of a test (dict name → array over THERMO_STEPS); ``scale``
    multiplies the deviator (to tell runs apart)."""
    step = THERMO_STEPS.astype(float)
    t = step / step[-1]
    zeros = np.zeros_like(t)
    ex = ey = None
    cycle = zeros
    if test == "drained":
        ea = 0.05 * t
        q = scale * (150e3 * np.sin(np.pi * t) + 50e3 * t)         # peak inside the run
        sxx = np.full_like(t, P0)
        szz = sxx + q
        ev = 0.01 * np.sin(np.pi * t)
        e = 0.62 - 0.01 * t
    elif test == "undrained":
        ea = 0.05 * t
        p = P0 * (1 - 0.5 * t)
        q = scale * 120e3 * t
        sxx, szz = p - q / 3, p + 2 * q / 3
        ev = zeros
        e = np.full_like(t, 0.62)
    elif test == "cyclic":
        ea = 0.005 * (2 / np.pi) * np.arcsin(np.sin(2 * np.pi * 3 * t))   # 3 cycles
        p = P0 * (1 - 0.6 * t)
        q = scale * 40e3 * np.sin(2 * np.pi * 3 * t)
        sxx, szz = p - q / 3, p + 2 * q / 3
        ev = zeros
        e = np.full_like(t, 0.62)
        cycle = 3 * t                        # the deck's cycle column: time / period
    elif test == "oedometer":
        szz = P0 + (1e6 - P0) * (1 - np.abs(1 - 2 * t))                 # up to 1 MPa and back
        k0 = np.where(t <= 0.5, 0.5, 0.5 + 0.6 * (2 * t - 1))           # higher on unloading
        sxx = k0 * szz
        ea = 0.03 * (szz - P0) / 0.9e6 + 0.01 * (t > 0.5) * (2 * t - 1)
        ev = ea
        ex = ey = zeros
        e = 0.62 - 1.62 * ev
    else:
        raise ValueError(test)
    p = (2 * sxx + szz) / 3
    q = szz - sxx
    if ex is None:
        ex = ey = -ea / 2
    return {"step": step, "time": step * 1e-6, "ea": ea, "ev": ev, "sxx": sxx, "syy": sxx,
            "szz": szz, "p": p, "q": q, "e": e, "inum": np.full_like(t, 2e-3), "ex": ex,
            "ey": ey, "nc": np.full_like(t, 18), "nf": np.full_like(t, 18),
            "ngap": np.full_like(t, 18), "nreg": np.full_like(t, 30),
            "zm": np.full_like(t, 4.0), "zmc": 1.5 + t, "zmf": 1.5 - t, "a": 0.2 * t,
            "ac": -1.5 + t, "af": 1.5 - t, "k0": 0.5 * (sxx + sxx) / szz, "cycle": cycle}


def write_run(runs, test, name=None, summary=None, scale=1.0, dumps=True):
    """A run folder as the decks write it: thermo.txt every 25 steps (a run boundary written
    twice), dumps every 100 steps, summary.json, log.lammps."""
    folder = Path(runs) / (name or DECK_NAMES[test])
    folder.mkdir(parents=True)
    cols = series(test, scale)
    lines = [f"# {THERMO_COLS}"] + [" ".join(f"{cols[c][k]:.10g}" for c in THERMO_COLS.split())
                                    for k in range(len(THERMO_STEPS))]
    lines.insert(6, lines[5])
    (folder / "thermo.txt").write_text("\n".join(lines) + "\n")
    (folder / "log.lammps").write_text("LAMMPS (22 Jul 2025)\n")
    data = {"test": name or DECK_NAMES[test], "sample": str(Path(runs) / "samples" /
            "quick_registry_walls_p100e3.restart"), "preset": "quick", "phase": "registry",
            "cell": "walls", "p0": P0, "inertial_target": 2e-3, "inertial_measured": 2.1e-3}
    data.update(summary or {})
    (folder / "summary.json").write_text(json.dumps(data))
    if dumps:
        write_dumps(folder)
    return folder


def write_sample(runs):
    (Path(runs) / "samples").mkdir(parents=True, exist_ok=True)
    (Path(runs) / "samples" / "quick_registry_walls_p100e3.json").write_text(json.dumps(
        {"N": 27, "e": 0.62, "p": 1.001e5, "Zm": 4.0, "fine_fraction": 0.5}))


def write_columns(folder, cols, wall="0:02:05"):
    """A run folder with the thermo columns given (thermo.txt: THERMO_COLS, then any other
    column of cols; the columns not given are zero), summary.json and log.lammps."""
    folder = Path(folder)
    names = THERMO_COLS.split() + [c for c in cols if c not in THERMO_COLS.split()]
    n = len(next(iter(cols.values())))
    data = np.zeros((n, len(names)))
    for k, name in enumerate(names):
        if name in cols:
            data[:, k] = cols[name]
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "thermo.txt").write_text("# " + " ".join(names) + "\n"
                                       + "\n".join(" ".join(repr(float(x)) for x in r) for r in data) + "\n")
    (folder / "summary.json").write_text(json.dumps({"inertial_target": 1e-3}))
    (folder / "log.lammps").write_text(f"Total wall time: {wall}\n")
