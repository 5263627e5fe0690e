"""The tables of validation/skeleton.md (issue 26): the mixture samples (item 3) and the drained
comparison (item 4), as Markdown.

Samples (--samples): per sample and seed of SAMPLES, from its summary (runs/<preset>/samples/
<sample>[_s<seed>].json, written by decks/prepare.in): e, fine share of the contacts, Z_m per
phase, the coarse contacts' share of p (share_p_coarse), rattlers, fabric anisotropy A,
registry pairs, the compaction friction and the cloud fraction the searches found.

Drained comparison:

Reads the workflow's run folders (validation/claims.py ConfigRun: the thermo rows through
tropdem_post) and prints, for each registry rule and variant present, q at εa = 1, 5, 10, 20 %
(kPa), εv at 20 % (%), and the share of q carried by the coarse contacts (thermo column sqc:
q of the coarse ball–ball contacts over that of all ball–ball contacts) at 1, 5, 10, 20 %.
Missing runs are listed as "not run". Compression positive, q = σ1 − σ3.

    python validation/skeleton_table.py RUNS_DIR [--level fast] [--seed 12345 ...]
    python validation/skeleton_table.py RUNS_DIR --samples [--seed 12345 777 4242]

RUNS_DIR is the workflow's runs/<preset> folder (e.g. runs/paper).
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import claims as C  # noqa: E402  (validation/ is not a package)

CONFIG = Path(__file__).resolve().parent.parent / "workflow" / "config.yaml"
STRAINS = (0.01, 0.05, 0.10, 0.20)
# (rule, variant, run key of the config): the paper preset's rule (extents) and the earlier
# one (touched), the same clouds
ROWS = (
    ("extents", "fine μr 0.37 (Table 2)", "drained_mixture"),
    ("extents", "fine μr 0.05, switched after the preparation", "skel_mur005"),
    ("extents", "fine μr 0.05, prepared with it", "skel_mur005_prep"),
    ("extents", "F0/D0 halved (0.75 N, 0.25 mm)", "f0d0_half"),
    ("extents", "F0/D0 doubled (3 N, 1 mm)", "f0d0_double"),
    ("touched", "fine μr 0.37 (Table 2)", "skel_touched"),
    ("touched", "fine μr 0.05, switched after the preparation", "skel_touched_mur005"),
    ("touched", "fine μr 0.05, prepared with it", "skel_touched_mur005_prep"),
    ("touched", "F0/D0 halved (0.75 N, 0.25 mm)", "skel_touched_f0d0_half"),
    ("touched", "F0/D0 doubled (3 N, 1 mm)", "skel_touched_f0d0_double"),
)


# (sample of the config, registry rule) of the samples table
SAMPLES = (("mix_e071", "extents"), ("mix_e071_touched", "touched"))


def _f(x: float, fmt: str) -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, fmt)


def row(run: C.ConfigRun) -> list[str]:
    """The table cells of one run (strings); a run without its folder gives 'not run'."""
    if not run.ok:
        return ["not run"] + [""] * 11
    s = run.sample or {}
    qs = [run.at("q", ea) / 1e3 for ea in STRAINS]
    shares = [run.at("sqc", ea) if "sqc" in run.t else math.nan for ea in STRAINS]
    ev20 = run.at("ev", 0.20) * 100
    return [_f(s.get("e"), ".3f"), _f(100 * s["fine_fraction"], ".1f") if "fine_fraction" in s else "–",
            _f(s.get("share_p_coarse"), ".2f")] + [_f(q, ".1f") for q in qs] + [_f(ev20, ".2f")] \
        + [_f(x, ".2f") for x in shares]


def table(runs_dir: Path, cfg: dict, level: str, seed: int) -> str:
    head = ("| registry | variant | e0 | fine share (%) | coarse share of p0 | q at 1 / 5 / 10 / 20 % (kPa) "
            "| | | | εv at 20 % (%) | coarse share of q at 1 / 5 / 10 / 20 % | | | |")
    lines = [head, "|" + "---|" * 14]
    for rule, variant, key in ROWS:
        r = C.ConfigRun(key, cfg, runs_dir, level, seed)
        lines.append("| " + " | ".join([rule, variant] + row(r)) + " |")
    return "\n".join(lines)


def samples_table(runs_dir: Path, cfg: dict, seeds: list[int]) -> str:
    """One row per sample of SAMPLES and seed; a missing summary reads 'not prepared'."""
    lines = ["| sample | registry | seed | e | fine share (%) | Z_m coarse / fine | coarse share of p "
             "| rattlers | A | registry pairs | μ_comp | cloud fraction |", "|" + "---|" * 12]
    for key, rule in SAMPLES:
        for seed in seeds:
            name = key + C.seed_suffix(cfg, seed)
            s = C.read_sample(runs_dir, name)
            if s is None:
                cells = ["not prepared"] + [""] * 8
            else:
                cells = [_f(s["e"], ".3f"), _f(100 * s["fine_fraction"], ".1f"),
                         f"{_f(s['Zm_coarse'], '.2f')} / {_f(s['Zm_fine'], '.2f')}",
                         _f(s["share_p_coarse"], ".2f"), str(int(s["rattlers"])), _f(s["A"], ".4f"),
                         str(int(s["registry_pairs"])), _f(s["mu_comp"], ".4f"),
                         _f(s["fraction"], ".4f") if "fraction" in s else "–"]
            lines.append("| " + " | ".join([name, rule, str(seed)] + cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs_dir", type=Path, help="the workflow's runs/<preset> folder")
    ap.add_argument("--level", default="fast")
    ap.add_argument("--seed", type=int, nargs="*", help="seeds (default: the config's first)")
    ap.add_argument("--samples", action="store_true",
                    help="the samples table (item 3) over the seeds instead")
    a = ap.parse_args(argv)
    cfg = yaml.safe_load(CONFIG.read_text())
    if a.samples:
        print(samples_table(a.runs_dir, cfg, a.seed or C.seed_values(cfg)))
        return 0
    for seed in a.seed or [C.seed_values(cfg)[0]]:
        print(f"\nSeed {seed}, level {a.level}, {a.runs_dir}:\n")
        print(table(a.runs_dir, cfg, a.level, seed))
    return 0


if __name__ == "__main__":
    sys.exit(main())
