"""The decks' dumps read by OVITO's own Python module (PyPI `ovito`, the optional extra
`.[ovito]`): particles with their radius, contacts as bonds with their phase and forces,
bonds coloured by phase. Skipped where `ovito` is not installed (it is ~120 MB with Qt)."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "postprocess"))

import numpy as np
import pytest

ovito = pytest.importorskip("ovito", reason="OVITO's Python module is not installed "
                            "(pip install ovito==3.17.2, or pip install '.[ovito]')")

from tests.helpers.runfolders import DUMP_STEPS, R, lattice, write_run
from tropdem_post import read_contacts, read_particles
from tropdem_post.ovito_view import PHASE_RGB, contact_columns, open_run


def test_run_folder_opens_in_ovito(tmp_path):
    folder = write_run(tmp_path, "drained")
    pipeline = open_run(folder)
    assert pipeline.source.num_frames == len(DUMP_STEPS)
    last = len(DUMP_STEPS) - 1
    data = pipeline.compute(last)
    assert data.attributes["Timestep"] == DUMP_STEPS[last]
    p = data.particles
    assert {"Particle Identifier", "Particle Type", "Radius", "Position", "Velocity",
            "Force"} <= set(p.keys())
    assert p.count == 27 and np.allclose(p["Radius"], R)
    x, rows = lattice(last)
    order = np.argsort(np.asarray(p["Particle Identifier"]))
    assert np.allclose(np.asarray(p["Position"])[order], x, rtol=1e-9, atol=1e-15)
    # contacts: every interacting pair of the dump (its phase-0 row removed)
    rows = rows[rows[:, 2] > 0]
    b = p.bonds
    assert b.count == len(rows) == 54
    ids = np.asarray(p["Particle Identifier"])
    topo = np.asarray(b["Topology"])
    pairs = {(int(ids[i]), int(ids[j])) for i, j in topo}
    assert pairs == {(int(r[0]), int(r[1])) for r in rows}
    ours = next(c for c in read_contacts(folder / "contacts.*.dump") if c.timestep == DUMP_STEPS[last])
    phase = np.asarray(b["phase"])
    assert sorted(phase.tolist()) == sorted(ours.phase.tolist())
    assert np.isclose(np.asarray(b["fn"]).sum(), ours.fn.sum())
    colour = np.asarray(b["Color"])
    assert np.allclose(colour[phase == 1], PHASE_RGB[1]) and np.allclose(colour[phase == 2], PHASE_RGB[2])


def test_contact_column_mapping_of_the_decks(tmp_path):
    folder = write_run(tmp_path, "cyclic")
    cols = contact_columns(folder / "contacts.*.dump")
    assert cols[:3] == ["Particle Identifiers.1", "Particle Identifiers.2", "phase"]
    assert "fn" in cols and "dz" in cols
