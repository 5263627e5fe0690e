"""Run the lab decks (decks/*.in) with the project's lmp (test helpers)."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np

from lmprun import engine_env, lmp_command

ROOT = Path(__file__).resolve().parent.parent
DECKS = ROOT / "decks"


def deck_head(decks: Path | None = None) -> str:
    """The start of a lab deck (decks/cyclic.in) up to the sample's name, without its test's
    check: deckdir, the options (tropdem_deck options: -var, preset, defaults) and
    common/sample_key.in (sample_name, sample_file ...). No simulation."""
    decks = Path(decks or DECKS)
    text = (decks / "cyclic.in").read_text().replace("&\n", "")
    out = []
    for line in text.splitlines():
        if line.startswith("#") or line.startswith("tropdem_deck check") or \
                line.startswith("variable name "):
            continue
        if line.startswith("variable deckdir"):
            line = f"variable deckdir index {decks}"
        out.append(line)
        if "common/sample_key.in" in line:
            return "\n".join(out) + "\n"
    raise AssertionError("decks/cyclic.in: no include of common/sample_key.in")


def deck_cmd(deck: str, runs: Path, nprocs: int = 1, **variables) -> list[str]:
    args = ["-in", str(DECKS / f"{deck}.in"), "-nocite", "-log", "none",
            "-var", "deckdir", str(DECKS), "-var", "runs", str(runs)]
    variables.setdefault("preset", "quick")
    for k, v in variables.items():
        args += ["-var", k, str(v)]
    return lmp_command(args, nprocs)


def run_deck(deck: str, runs: Path, check: bool = True, nprocs: int = 1,
             timeout: float = 900, **variables) -> subprocess.CompletedProcess:
    proc = subprocess.run(deck_cmd(deck, runs, nprocs, **variables), cwd=runs.parent,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=timeout,
                          env=engine_env({"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}))
    if check and proc.returncode != 0:
        raise AssertionError(f"{deck} exited {proc.returncode}:\n{proc.stdout[-4000:]}")
    return proc


def thermo(path: Path) -> dict[str, np.ndarray]:
    """The decks' thermo.txt: '# name name ...' header then rows."""
    lines = Path(path).read_text().splitlines()
    names = lines[0].lstrip("#").split()
    data = np.array([ln.split() for ln in lines[1:] if ln and not ln.startswith("#")], dtype=float)
    return {n: data[:, k] for k, n in enumerate(names)}


def summary(path: Path) -> dict:
    return json.loads(Path(path).read_text())
