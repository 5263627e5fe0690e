"""The paper's workflow (workflow/Snakefile, workflow/config.yaml) and its report writer
(validation/report.py): the DAG of every target resolves, one figure group runs end to end on
the quick level, and the report's verdicts follow from the numbers."""
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml
from tests.helpers.runfolders import write_columns

ROOT = Path(__file__).resolve().parents[2]
SNAKEFILE = ROOT / "workflow" / "Snakefile"
CONFIG = yaml.safe_load((ROOT / "workflow" / "config.yaml").read_text())
SNAKEMAKE = Path(sys.executable).with_name("snakemake")
sys.path.insert(0, str(ROOT / "validation"))
import claims  # noqa: E402
import report  # noqa: E402


def snakemake(workdir: Path, *args: str, dry: bool = True) -> subprocess.CompletedProcess:
    cmd = [str(SNAKEMAKE), "-s", str(SNAKEFILE), "--directory", str(workdir), "--cores", "2",
           *(["-n"] if dry else []), *args]
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          timeout=1200)


def job_counts(out: str) -> dict[str, int]:
    """The 'Job stats' table of a (dry) run: rule -> number of jobs."""
    block = out[out.index("Job stats:"):]
    counts = {}
    for ln in block.splitlines()[3:]:
        w = ln.split()
        if len(w) != 2 or not w[1].isdigit():
            break
        counts[w[0]] = int(w[1])
    return counts


def expected(groups: list[str], level: str = "fast") -> dict[str, int]:
    """Jobs of the groups, counted from the config and the claims table (distinct samples and
    runs on each seed of their group: a run's sample, the claims' runs and samples, and the
    sample whose cloud or compaction friction another uses: cloud_of, compaction_of); tables: the figures' runs on each
    seed of their group (a seeded group's figures are the seeds' bands)."""
    runs, samples = set(), set()
    for g in groups:
        rs, ss = claims.group_items(CONFIG, g)
        for seed in claims.group_seeds(CONFIG, level, g):
            runs |= {(r, seed) for r in rs}
            samples |= {(s, seed) for s in ss}
    samples |= {(CONFIG["samples"][s][k], seed) for s, seed in samples
                for k in ("cloud_of", "compaction_of") if k in CONFIG["samples"][s]}
    figured = {(r, seed) for g in groups for r in CONFIG["groups"][g]["runs"]
               for seed in claims.group_seeds(CONFIG, level, g)}
    return {"sample": len(samples), "lab": len(runs), "table": len(figured),
            "figures": len(groups), "section": len(groups)}


def dry_all(workdir: Path, level: str) -> None:
    """rule all and the fig<G> rules of every group resolve, with the config's job counts."""
    groups = list(CONFIG["groups"])
    proc = snakemake(workdir, "--config", f"level={level}")            # rule all: everything
    assert proc.returncode == 0, proc.stdout[-3000:]
    counts = job_counts(proc.stdout)
    for rule, n in expected(groups, level).items():
        assert counts.get(rule, 0) == n, (rule, counts)
    assert counts["report"] == 1
    # the level comparison: with everything at the two compared levels only
    assert counts.get("levels", 0) == (level in (CONFIG["compare_levels"]["reference"],
                                                 CONFIG["compare_levels"]["cheap"]))
    proc = snakemake(workdir, *[f"fig{g}" for g in groups], "--config", f"level={level}")
    assert proc.returncode == 0, proc.stdout[-3000:]
    assert job_counts(proc.stdout)["section"] == len(groups)


def test_dag_resolves_fast_level(tmp_path):
    dry_all(tmp_path, "fast")


@pytest.mark.slow
@pytest.mark.parametrize("level", ["paper", "fast", "quick"])
def test_dag_resolves_on_every_target(tmp_path, level):
    """Every level, every group by fig=N (the group's number and its last figure)."""
    dry_all(tmp_path, level)
    for g in CONFIG["groups"]:
        for fig in {g, str(CONFIG["groups"][g]["figures"][-1])}:
            proc = snakemake(tmp_path, "--config", f"level={level}", f"fig={fig}")
            assert proc.returncode == 0, proc.stdout[-3000:]
            counts = job_counts(proc.stdout)
            for rule, n in expected([g], level).items():
                assert counts.get(rule, 0) == n, (g, fig, rule, counts)


def test_levels_differ_only_in_the_inertial_number(tmp_path):
    """paper and fast run the same commands but for -var inertial (1e-4 vs 1e-3)."""
    cmds = {}
    for level in ("paper", "fast"):
        proc = snakemake(tmp_path, "-p", "--config", f"level={level}", "fig=7")
        assert proc.returncode == 0, proc.stdout[-3000:]
        cmds[level] = sorted(ln for ln in proc.stdout.splitlines() if "-in " in ln and "lmp" in ln)
    assert len(cmds["paper"]) == 6                   # 3 samples, 3 drained tests (one seed at paper)
    # the fast level's first seed (the paper level runs one; the others are named _s<seed>)
    cmds["fast"] = [c for c in cmds["fast"] if not re.search(r"_s\d+[ .]", c)]
    assert len(cmds["fast"]) == len(cmds["paper"])
    for a, b in zip(cmds["paper"], cmds["fast"]):
        a = a.replace("paper_", "LEVEL_").replace("-var inertial 0.0001", "-var inertial I")
        b = b.replace("fast_", "LEVEL_").replace("-var inertial 0.001", "-var inertial I")
        assert a == b
    assert all("-var inertial 0.0001" in c for c in cmds["paper"] if "prepare.in" not in c)


def test_bad_level_and_figure_stop_with_an_error(tmp_path):
    for arg, word in (("level=slow", "level=slow"), ("fig=99", "fig=99")):
        proc = snakemake(tmp_path, "--config", arg)
        assert proc.returncode != 0 and f"ERROR: --config {word}" in proc.stdout


# ------------------------------------------------------------------ report: verdicts from numbers
def fake_run(runs_dir: Path, level: str, key: str, cols: dict[str, np.ndarray], sample: dict):
    """A run folder as the decks write it (thermo.txt, summary.json) and its sample's JSON."""
    write_columns(runs_dir / f"{level}_{key}", cols)
    s = runs_dir / "samples"
    s.mkdir(exist_ok=True)
    (s / f"{CONFIG['runs'][key]['sample']}.json").write_text(json.dumps(sample))


def verdicts(section: str) -> list[str]:
    return claims.VERDICT_RE.findall(section)


def test_report_undrained_envelope_verdict(tmp_path, monkeypatch):
    """Figs. 17-18 on the first seed only (of three): one steady M = q/p' -> reproduced on
    1 seed of 3; the denser sample's p' falling more -> not reproduced; the drained runs of the
    one-CSL claim missing -> not run; one end state off by 30 % -> not reproduced; a missing
    run -> not run (the validation/claims.py verdicts: tests/validation/test_validation_claims.py)."""
    monkeypatch.chdir(tmp_path)
    runs_dir = tmp_path / "runs" / "paper"
    keys = CONFIG["groups"]["17"]["runs"]
    ea = np.linspace(0, 0.3, 31)
    for k, key in enumerate(keys):
        ramp = np.minimum(ea / 0.2, 1)                               # steady from 20 %
        p = 100e3 + (-40e3 + 10e3 * k) * ramp
        fake_run(runs_dir, "fast", key, {"ea": ea, "p": p, "q": 1.2 * p * ramp,
                                         "e": 0.69 + 0 * ea}, {})
    text = report.section(CONFIG, "fast", "17", tmp_path)
    assert verdicts(text) == ["reproduced", "not reproduced", "not run"]
    assert "M e 0.69, 100 kPa 1.2;" in text and "(1 seed of 3)" in text
    assert "| fast_und_p510 | 2.1 |" in text.replace("triaxial_undrained ", "")  # wall time 2.1 min
    # the group's config notes (what differs from the paper) are in its section, under a
    # heading that a group without notes does not get
    notes = ["e 0.82 cannot be made at 510 kPa (measured)", "second note"]
    cfg = dict(CONFIG, groups=dict(CONFIG["groups"], **{"17": dict(CONFIG["groups"]["17"], notes=notes)}))
    with_notes = report.section(cfg, "fast", "17", tmp_path)
    assert all(f"- {n}" in with_notes for n in notes) and "What differs from the paper" in with_notes
    cfg["groups"]["17"] = {k: v for k, v in CONFIG["groups"]["17"].items() if k != "notes"}
    assert "What differs from the paper" not in report.section(cfg, "fast", "17", tmp_path)
    t = (runs_dir / f"fast_{keys[0]}" / "thermo.txt")
    lines = t.read_text().splitlines()
    w = lines[-1].split()
    w[8] = str(float(w[8]) * 1.3)                                   # q at the end x 1.3
    t.write_text("\n".join(lines[:-1] + [" ".join(w)]) + "\n")
    assert verdicts(report.section(CONFIG, "fast", "17", tmp_path))[0] == "not reproduced"
    (runs_dir / f"fast_{keys[1]}" / "summary.json").unlink()
    assert verdicts(report.section(CONFIG, "fast", "17", tmp_path))[0] == "not run"


def test_report_contraction_onset_and_assembly(tmp_path, monkeypatch):
    """Fig. 16: the strain of the largest contraction is read on the loading branch (unload-
    reload loops left out); REPORT.md lists every group, 'not run' where no section exists."""
    monkeypatch.chdir(tmp_path)
    runs_dir = tmp_path / "runs" / "paper"
    for k, key in enumerate(CONFIG["groups"]["16"]["runs"]):
        s = np.linspace(0, 0.21, 211)
        ea = np.where((s > 0.05) & (s < 0.06), 0.05 - (s - 0.05), s)    # a loop: back by 1 %
        onset = 0.13 + 0.02 * k
        ev = np.where(ea < onset, 0.05 * ea / onset, 0.05 - 0.1 * (ea - onset))
        fake_run(runs_dir, "fast", key, {"ea": ea, "ev": ev, "q": 1e5 * ea, "p": 1e5 + 0 * ea}, {})
    text = report.section(CONFIG, "fast", "16", tmp_path)
    assert verdicts(text) == ["reproduced"]
    for role, onset in (("p100", 13), ("p200", 15), ("p400", 17)):
        assert f"εa at the largest contraction {role} (%) {onset};" in text
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    (out / "sections" / "fig16.md").write_text(text)
    cfg = dict(CONFIG, levels=dict(CONFIG["levels"], fast=dict(CONFIG["levels"]["fast"], out=str(out))))
    full = report.assemble(cfg, "fast", out / "REPORT.md")
    for g in CONFIG["groups"].values():
        assert g["title"] in full
    # every group but 16, and the level comparison (after the Figs. 7-9 section)
    assert full.count("not run (`make paper LEVEL=fast FIG=") == len(CONFIG["groups"])
    assert full.index("## Figs. 7-9") < full.index("FIG=levels`)") < full.index("## Figs. 10-11")


def test_report_lists_the_changes_after_each_sections_runs(tmp_path, monkeypatch):
    """assemble: per section, the commits that changed decks/ or pair_styles/src/ (not their
    *.md) after its runs' commit, counted by git in a repository built here; 'run commit not
    known' for a section without one or with a commit git does not have."""
    repo = tmp_path / "repo"
    (repo / "decks").mkdir(parents=True)

    def commit(path: str, text: str, msg: str) -> str:
        f = repo / path
        f.parent.mkdir(parents=True, exist_ok=True)
        f.write_text(text)
        git = ["git", "-C", str(repo), "-c", "user.name=t", "-c", "user.email=t@t"]
        subprocess.run(git + ["add", "-A"], check=True)
        subprocess.run(git + ["commit", "-q", "-m", msg], check=True)
        return subprocess.run(git + ["rev-parse", "--short=12", "HEAD"], check=True, text=True,
                              stdout=subprocess.PIPE).stdout.strip()
    subprocess.run(["git", "init", "-q", str(repo)], check=True)
    run_at = commit("decks/a.in", "1", "first")
    commit("decks/README.md", "doc", "a manual page only")
    commit("postprocess/x.py", "1", "not watched")
    c2 = commit("decks/a.in", "2", "deck change")
    c3 = commit("pair_styles/src/p.cpp", "3", "plugin change")
    monkeypatch.setattr(report, "ROOT", repo)
    out = tmp_path / "validation"
    (out / "sections").mkdir(parents=True)
    line = "Level `fast` (preset paper, I = 0.001); runs finished 2026-12-15 at commit {}; section written"
    (out / "sections" / "fig16.md").write_text("## t16\n\n" + line.format(run_at) + "\n\n**reproduced**\n")
    (out / "sections" / "fig17.md").write_text("## t17\n\n" + line.format(c2) + "\n")
    (out / "sections" / "fig19.md").write_text("## t19\n\n" + line.format("0123456789ab") + "\n")
    cfg = dict(CONFIG, levels=dict(CONFIG["levels"], fast=dict(CONFIG["levels"]["fast"], out=str(out))))
    full = report.assemble(cfg, "fast", out / "REPORT.md")
    rows = {ln.split(" | ")[0].lstrip("| "): ln.rstrip(" |").split(" | ")[-1]
            for ln in full.splitlines() if ln.startswith("| ")}
    g = CONFIG["groups"]
    assert rows[g["16"]["title"]] == f"2 (newest {c3[:7]})"
    assert rows[g["17"]["title"]] == f"1 (newest {c3[:7]})"
    assert rows[g["19"]["title"]] == "run commit not known"
    assert rows[g["15"]["title"]] == "–"                        # not run
    listed = [ln for ln in full.splitlines() if ln.startswith(f"- {c3[:7]}") or ln.startswith(f"- {c2[:7]}")]
    assert [ln.split()[-2:] for ln in listed] == [["plugin", "change"], ["deck", "change"]]
    assert "manual page only" not in full and "not watched" not in full


# ------------------------------------------------------------------ one group end to end (quick)
@pytest.mark.slow
def test_quick_cyclic_group_end_to_end(tmp_path):
    """make paper LEVEL=quick FIG=19: sample -> three cyclic tests -> tables -> figures ->
    section -> REPORT.md; the report's numbers are those of the runs; a second call has
    nothing to do."""
    proc = snakemake(tmp_path, "--config", "level=quick", "fig=19", dry=False)
    assert proc.returncode == 0, proc.stdout[-4000:]
    out = tmp_path / "runs" / "quick" / "validation"
    rep = (out / "REPORT.md").read_text()
    sec = (out / "sections" / "fig19.md").read_text()
    assert sec in rep and "Quick level" in rep
    assert len(verdicts(sec)) == 3 and "not run" not in verdicts(sec)
    shown = out / report.SHOWN / "fig19"                         # the figures the report shows
    figs = [tmp_path / ln.split("\t")[0] for ln in (shown / "figures.txt").read_text().splitlines()]
    assert len(figs) == 3 and all(Path(f).read_bytes()[:4] == b"\x89PNG" for f in figs)
    assert sorted(p.name for p in shown.glob("*.png")) == sorted(Path(f).name for f in figs)
    for f in figs:                                              # linked from the report
        assert f"]({report.SHOWN}/fig19/{Path(f).name})" in rep
    # p'/p0 at the end of each run, from its own thermo table
    for key in CONFIG["groups"]["19"]["runs"]:
        t = np.loadtxt(tmp_path / "runs" / "quick" / f"quick_{key}" / "thermo.txt")
        assert t[-1, 24] == pytest.approx(3.0, abs=1e-3)         # cycle column: 3 cycles
        assert f"{t[-1, 7] / t[0, 7]:.3f}" in sec
    again = snakemake(tmp_path, "--config", "level=quick", "fig=19")
    assert "Nothing to be done" in again.stdout


@pytest.mark.slow
def test_level_comparison_quick_stand_in(tmp_path):
    """The level comparison (rule levels, compare_levels) with two quick-preset levels standing
    in for paper and fast: 'not run' while the reference level's run is missing; once it is
    there, the cheaper level's REPORT.md is made again and has q and εv of both runs at the
    strains, read here from their own thermo tables, and their differences."""
    cfg = tmp_path / "levels.yaml"
    cfg.write_text(yaml.safe_dump({
        "levels": {"qref": {"preset": "quick", "inertial": 1e-3, "out": "out_ref"},
                   "qcheap": {"preset": "quick", "inertial": 2e-3, "out": "out_cheap"}},
        "compare_levels": {"run": "drained_mixture", "group": "7", "reference": "qref",
                           "cheap": "qcheap", "strains": [0.01, 0.02, 0.04]}}))
    args = ("--configfile", str(cfg), "--config", "fig=levels")
    proc = snakemake(tmp_path, *args, "level=qcheap", dry=False)
    assert proc.returncode == 0, proc.stdout[-4000:]
    rep = (tmp_path / "out_cheap" / "REPORT.md").read_text()
    assert "not run: level `qref`" in rep
    assert re.search(r"\| Level `qref` \(I = 0.001\) vs level `qcheap` .*\| not run \|", rep)
    proc = snakemake(tmp_path, *args, "level=qref", dry=False)
    assert proc.returncode == 0, proc.stdout[-4000:]
    proc = snakemake(tmp_path, *args, "level=qcheap", dry=False)          # the run appeared
    assert proc.returncode == 0, proc.stdout[-4000:]
    rep = (tmp_path / "out_cheap" / "REPORT.md").read_text()
    assert "not run: level" not in rep and "| measured |" in rep
    t = {lv: np.loadtxt(tmp_path / "runs" / "quick" / f"{lv}_drained_mixture" / "thermo.txt")
         for lv in ("qref", "qcheap")}
    for lv, tab in t.items():
        assert f"| `{lv}` | {'0.001' if lv == 'qref' else '0.002'} |" in rep
    for e in (0.01, 0.02, 0.04):
        # loading branch (quick preset: one unload-reload loop at 2 %)
        q, v = {}, {}
        for lv, tab in t.items():
            ea = tab[:, 2]
            keep = ea >= np.maximum.accumulate(ea) - 1e-12
            q[lv] = np.interp(e, ea[keep], tab[keep, 8]) / 1e3
            v[lv] = np.interp(e, ea[keep], tab[keep, 3]) * 100
        row = (f"| {100 * e:.2f} | {q['qref']:.1f} | {q['qcheap']:.1f} | "
               f"{q['qcheap'] - q['qref']:.1f} | {100 * (q['qcheap'] - q['qref']) / q['qref']:.2f} | "
               f"{v['qref']:.2f} | {v['qcheap']:.2f} | {v['qcheap'] - v['qref']:.2f} |")
        assert row in rep, (row, rep)
    assert q["qref"] != q["qcheap"]                       # two different runs, not one read twice
