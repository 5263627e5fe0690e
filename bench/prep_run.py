"""One preparation (decks/prepare.in) run and measured for the benchmarks of the preparation
(bench/prep_search.py, bench/prep_costs.py): CPU and wall time, the sample's summary, the
searches' trials; an earlier commit's decks unpacked to run with the same plugin build."""
from __future__ import annotations

import io
import os
import platform
import subprocess
import tarfile
import time
import json
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LMP = ROOT / ".venv" / "bin" / "lmp"


def loadavg() -> str:
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True,
                          check=True).stdout.strip()


def extract_decks(rev: str, dest: Path) -> Path:
    """decks/ of commit rev, unpacked under dest (once)."""
    out = dest / f"decks_{rev}"
    if not (out / "prepare.in").is_file():
        data = subprocess.run(["git", "archive", rev, "decks"], cwd=ROOT, capture_output=True,
                              check=True).stdout
        with tarfile.open(fileobj=io.BytesIO(data)) as tf:
            tf.extractall(dest / f"tmp_{rev}")
        (dest / f"tmp_{rev}" / "decks").rename(out)
    return out


def trials(path: Path) -> list[str]:
    return path.read_text().splitlines() if path.is_file() else []


def run_prepare(decks: Path, runs: Path, variables: dict) -> dict:
    """decks/prepare.in of the folder decks with variables, its runs in runs: the exit status,
    CPU (user + system, s) and wall time (s), the sample's summary (.json) and its trials."""
    v = dict(variables, runs=str(runs), deckdir=str(decks), overwrite="yes")
    cmd = [str(LMP), "-in", str(decks / "prepare.in"), "-log", "none", "-nocite"]
    for k, x in v.items():
        cmd += ["-var", k, str(x)]
    runs.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    with open(runs / "out.txt", "w") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, cwd=runs)
        _, status, ru = os.wait4(proc.pid, 0)
    wall = time.monotonic() - t0
    jsons = sorted((runs / "samples").glob("*.json"))
    s = json.loads(jsons[0].read_text()) if jsons else {}
    prep = [p for p in (runs / "samples").glob("*_prep") if p.is_dir()]
    mu = trials(prep[0] / "mu_search.txt") if prep else []
    fine = trials(prep[0] / "fine_search.txt") if prep else []
    return {"status": os.waitstatus_to_exitcode(status), "cpu": ru.ru_utime + ru.ru_stime,
            "wall": wall, "e": s.get("e"), "fine": s.get("fine_fraction"),
            "mu_comp": s.get("mu_comp"), "fraction": s.get("fraction"), "summary": s,
            "mu_trials": mu, "fine_trials": fine}


def machine() -> str:
    model = next((ln.split(":", 1)[1].strip() for ln in Path("/proc/cpuinfo").read_text().splitlines()
                  if ln.startswith("model name")), platform.processor())
    return f"{os.cpu_count()}-core {model} ({platform.node()})"


