"""The deck options a sample takes from another, already prepared sample (workflow/config.yaml:
``cloud_of``, ``compaction_of``), read from that sample's summary ``.json`` at run time:

    python workflow/sample_vars.py SAMPLE.json overlaps fraction [mu_comp]
    -> -var overlaps 2000 -var fraction 0.3283 -var mu_comp 0.2296

The values are those its preparation used (after its searches): ``overlaps`` (pairs),
``fraction`` (solid fraction of the generated cloud), ``mu_comp`` (compaction friction)."""
from __future__ import annotations

import json
import sys
from pathlib import Path

# what each reference takes: the generated cloud; the cloud and its compaction friction
TAKES = {"cloud_of": ("overlaps", "fraction"), "compaction_of": ("overlaps", "fraction", "mu_comp")}


def deck_args(summary: Path, names: list[str]) -> list[str]:
    """``-var NAME VALUE`` for each of ``names`` from the sample summary ``summary``."""
    d = json.loads(Path(summary).read_text())
    missing = [n for n in names if n not in d]
    if missing:
        raise SystemExit(f"ERROR: {summary}: no {', '.join(missing)} (a sample prepared before "
                         "the .json recorded it: prepare it again)")
    out: list[str] = []
    for n in names:
        out += ["-var", n, str(d[n])]
    return out


if __name__ == "__main__":
    if len(sys.argv) < 3:
        raise SystemExit("usage: sample_vars.py SAMPLE.json NAME [NAME ...]")
    print(" ".join(deck_args(Path(sys.argv[1]), sys.argv[2:])))
