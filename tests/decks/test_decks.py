"""The lab decks on the quick preset: each shows its defining property.

The quick preset is the paper's physics on 400 spheres (D_max/D_min = 4) with a larger
inertial number (2e-3) and shorter paths, so every deck runs in seconds.
"""
import os
import re
import signal
import subprocess
import time

import numpy as np
import pytest

import tropdem_post as tp
from tests.helpers.decks_helpers import DECKS, deck_cmd, run_deck, summary, thermo
from tests.helpers.lmprun import engine_env

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """A runs folder with the default quick sample prepared once."""
    runs = tmp_path_factory.mktemp("decks") / "runs"
    run_deck("prepare", runs)
    return runs


def sample_base(runs, phase="registry", cell="walls", p0_kpa="100"):
    """The one prepared sample of these settings (its name ends with the key of all its
    parameters)."""
    found = sorted((runs / "samples").glob(f"quick_{phase}_{cell}_p{p0_kpa}kPa_*.restart"))
    assert len(found) == 1, found
    return found[0].with_suffix("")


def test_prepare_summary_matches_postprocessor(runs):
    base = sample_base(runs)
    s = summary(base.with_suffix(".json"))
    assert s["N"] == 400 and s["registry_pairs"] > 0
    assert abs(s["p"] - 1e5) / 1e5 < 0.03
    frame = next(iter(tp.read_contacts(base.with_name(base.name + ".contacts.dump"))))
    parts = next(iter(tp.read_particles(base.with_name(base.name + ".particles.dump"))))
    # rattlers: ball-wall contacts count (contacts of any type), as compute contact/phases
    coord = tp.coordination(parts.ids, frame, parts.extra["nwall"])
    counts = tp.contact_counts(frame)
    assert counts["n_contacts_coarse"] == s["contacts_coarse"]
    assert counts["n_contacts_fine"] == s["contacts_fine"]
    assert counts["n_attraction"] == s["contacts_attraction"]
    assert coord["n_rattlers"] == s["rattlers"]
    for key in ("Z", "Z_coarse", "Z_fine", "Zm", "Zm_coarse", "Zm_fine"):
        assert coord[key] == pytest.approx(s[key], rel=1e-8), key
    for key, sub in (("A", frame), ("A_coarse", frame.of_phase("coarse")), ("A_fine", frame.of_phase("fine"))):
        a = tp.anisotropy(tp.contact_fabric(sub))
        assert a == pytest.approx(s[key], rel=1e-6, abs=1e-9), key
    # d50 by mass of the dumped spheres: the packing command's value the lab decks are given
    d = np.sort(2 * parts.radius)
    cum = np.cumsum(d ** 3)
    assert s["d50"] == pytest.approx(d[np.searchsorted(cum, 0.5 * cum[-1])], rel=1e-9)
    assert s["e"] > 0 and s["fine_fraction"] == pytest.approx(
        counts["fine_fraction"], rel=1e-8)
    # which phase carries the stress: the coarse contacts' share of the ball-ball p
    from tropdem_post.tables import contact_row
    row = contact_row(frame, 1.0)      # the shares and ratios do not depend on the volume
    assert s["share_p_coarse"] == pytest.approx(row["share_p_coarse"], rel=1e-6)
    assert 0 < s["share_p_coarse"] < 1 and s["p_walls"] > 0
    assert s["p_coarse"] / s["p_fine"] == pytest.approx(row["lw_p_coarse"] / row["lw_p_fine"], rel=1e-6)


def test_coarse_fraction_grows_with_overlaps(tmp_path):
    fractions = []
    for k, overlaps in enumerate((20, 80, 160)):
        runs = tmp_path / f"o{overlaps}"
        run_deck("prepare", runs, overlaps=overlaps)
        s = summary(sample_base(runs).with_suffix(".json"))
        fractions.append(1.0 - s["fine_fraction"])
    assert fractions[0] < fractions[1] < fractions[2], fractions


def test_pure_samples(tmp_path):
    for phase in ("coarse", "fine"):
        runs = tmp_path / phase
        run_deck("prepare", runs, phase=phase)
        s = summary(sample_base(runs, phase=phase).with_suffix(".json"))
        assert s["registry_pairs"] == 0
        if phase == "coarse":
            assert s["contacts_fine"] == 0 and s["contacts_coarse"] > 0
        else:
            assert s["contacts_coarse"] == 0 and s["contacts_fine"] > 0


def test_drained_keeps_sigma3(runs):
    proc = run_deck("triaxial_drained", runs)
    assert "preparing" not in proc.stdout       # the fixture's sample is found, not re-made
    t = thermo(runs / "triaxial_drained" / "thermo.txt")
    late = t["ea"] > 0.005
    assert t["ea"].max() == pytest.approx(0.05, rel=0.02)
    # the PFC servo corrects a fixed fraction of the force error per step, so its lag grows
    # with strain rate x dt: at the quick preset's I = 2e-3, 2.7 % at dtfactor 0.2 and 4.3 % at
    # 0.4 (bench/RESULTS.md, "Time step"; the paper's I = 1e-4 is 20 times slower)
    for s in ("sxx", "syy"):
        assert np.abs(t[s][late] / 1e5 - 1).max() < 0.05, s
    assert t["q"].max() > 2e4
    # the unload-reload loop at 2 % axial strain: the strain goes back by loop_depth (0.4 %)
    k = int(np.argmax(t["ea"] > 0.0195))
    after = t["ea"][k:]
    assert after.min() == pytest.approx(0.016, abs=3e-4)
    assert np.all(np.diff(after[np.argmin(after):]) > 0)     # then reloads to the end
    # unloading: the deviator drops while the strain goes back
    assert t["q"][k + int(np.argmin(after))] < 0.5 * t["q"][k]


def _start(t, p0=1e5):
    """The first rows of a shear: the largest fall of q below its running maximum before
    eps_a = 0.5 % (an overshoot), the peak sigma_zz rise before 0.2 % and q there, in p0."""
    early, start = t["ea"] < 0.005, t["ea"] < 0.002
    q = t["q"][early] / p0
    fall = (np.maximum.accumulate(q) - q).max()
    return fall, (t["szz"][start].max() - t["szz"][0]) / p0, np.interp(0.002, t["ea"], t["q"]) / p0


def test_ramp_removes_the_start_overshoot(runs):
    """Wall cell, drained, ramp 0 (the full rate at once) against the default ramp
    (fix tropdem/path's ramp, common/path.in). Without it the axial walls hit the sample at rest with v = erate L/2:
    sigma_zz jumps by the impact stress of an elastic medium, rho_b c v, with c = sqrt(M/rho_b)
    and M = Z_m phi E_c/4 (the Voigt estimate for linear contacts with k_t = k_n; measured
    1.35 and 1.19 times it at N = 400 and 1600), then q falls back (0.17 p0 at N = 400); with
    the ramp q rises from zero without falling back (measured fall 0.018 p0) and stays below
    the q it reaches at 0.2 %."""
    out = {}
    for ramp in ("0", "4"):
        name = f"drained_ramp{ramp}"
        proc = run_deck("triaxial_drained", runs, name=name, ramp=ramp, ea_max=0.006)
        t = thermo(runs / name / "thermo.txt")
        rate = float(proc.stdout.split(" 1/s (I = ")[0].rsplit("strain rate ", 1)[1])
        out[ramp] = t, rate
    (t0, rate), (t4, _) = out["0"], out["4"]
    e0, zm = t0["e"][0], t0["zm"][0]
    rho_b = 2710 / (1 + e0)
    c = np.sqrt(zm / (1 + e0) * 370e6 / 4 / rho_b)
    impact = rho_b * c * rate * np.cbrt(t0["volume"][0]) / 2 / 1e5
    fall0, jump0, q0 = _start(t0)
    fall4, jump4, q4 = _start(t4)
    assert 0.7 * impact < jump0 < 2 * impact, (jump0, impact)
    assert fall0 > 0.08                      # the overshoot without the ramp
    assert fall4 < 0.04                      # none with it
    assert abs(t4["q"][1]) < 0.03e5          # the first row: the walls barely moved
    assert (t4["q"][t4["ea"] < 0.002].max() / 1e5) < q4 + 0.02


def test_drained_dumps_give_the_cell_quantities(runs, tmp_path):
    """The post-processed dumps of a wall-cell run: a thermo row (with the cell volume) at
    every frame, so e, eps_a, eps_v of every frame are the cell's; the Love-Weber stress of the
    dumps (ball-wall contacts included, cell volume) is the wall stress up to the unbalanced
    forces of a sheared sample (up to 3.5 % of p at the unload of the loop, I = 2e-3; to round-off in tests/plugin/test_cell_dump_stress.py).
    Without the thermo the wall-cell frames have no volume: a clear error, no table."""
    from tropdem_post.cli import main
    rd = runs / "triaxial_drained"
    if not (rd / "thermo.txt").exists():
        run_deck("triaxial_drained", runs)
    out = tmp_path / "d.csv"
    args = ["table", "-p", str(rd / "particles.*.dump"), "-c", str(rd / "contacts.*.dump")]
    assert main(args + ["-t", str(rd / "thermo.txt"), "-o", str(out)]) == 0
    import pandas as pd
    df = pd.read_csv(out)
    assert len(df) >= 5 and df["th_volume"].notna().all()
    assert np.allclose(df["volume"], df["th_volume"], rtol=1e-12)
    assert np.allclose(df["e"], df["th_e"], rtol=1e-8)
    assert df["ea"].notna().all() and df["ev"].notna().all()
    assert df["ea"].iloc[-1] == pytest.approx(0.05, rel=0.02)
    # a frame on a strain reversal (the step a leg starts, legs.txt, or the next) is a transient:
    # the walls turn at once, the interior follows a few steps later (the quick test's frame at
    # step 4440, the loop's reversal at 4439: dump p 2.8 %, sigma_zz 7.1 % of p off the walls';
    # the frames moved there when the rate rule changed the step count). The others, in a
    # steady leg, within 2 % (p) and 5 % (sigma_zz) as before.
    legs = np.loadtxt(rd / "legs.txt", dtype=int)[1:, 0]          # the reversals
    steady = np.array([np.abs(legs - st).min() > 1 for st in df["step"]])
    assert steady.sum() >= 5
    d = df[steady]
    assert np.abs(d["p"] / d["th_p"] - 1).max() < 0.02
    assert (np.abs(d["lw_szz"] - d["th_szz"]) / d["th_p"]).max() < 0.05
    # which phase carries the stress: the thermo's compute contact/phases values (pc qc pf qf
    # pw qw, the decks' thermo row) are the dump frames' partial stresses of the same step
    # (%.6g in thermo.txt), the phases and the walls add up to the dump stress of the cell
    for th, lw in (("pc", "lw_p_coarse"), ("qc", "lw_q_axi_coarse"), ("pf", "lw_p_fine"),
                   ("qf", "lw_q_axi_fine"), ("pw", "lw_p_walls"), ("qw", "lw_q_axi_walls")):
        assert np.allclose(df[f"th_{th}"], df[lw], rtol=1e-5, atol=1e-5 * df["th_p"].max()), th
    assert np.allclose(df["lw_p_coarse"] + df["lw_p_fine"] + df["lw_p_walls"], df["lw_p"],
                       rtol=1e-9)
    for th, share in (("spc", "share_p_coarse"), ("spf", "share_p_fine")):
        assert np.allclose(df[f"th_{th}"], df[share], rtol=1e-4), th
    assert ((df["share_p_coarse"] > 0.05) & (df["share_p_fine"] > 0.05)).all()
    assert main(args + ["-o", str(tmp_path / "nothermo.csv")]) == 2
    assert not (tmp_path / "nothermo.csv").exists()


def test_undrained_and_cyclic_keep_volume(runs):
    # the prepared sample named with -var sample is found (neither an error nor re-made)
    proc = run_deck("triaxial_undrained", runs, sample=sample_base(runs).name)
    assert "preparing" not in proc.stdout
    run_deck("cyclic", runs)
    for name in ("triaxial_undrained", "cyclic"):
        t = thermo(runs / name / "thermo.txt")
        assert np.abs(t["ev"]).max() < 1e-9, name
        assert np.ptp(t["e"]) < 1e-9 * t["e"][0], name
    t = thermo(runs / "cyclic" / "thermo.txt")
    assert t["cycle"].max() == pytest.approx(3.0, abs=0.02)       # quick: 3 cycles
    # amplitude 0.5 %: the rows sample the triangle, so a peak is seen within one row's strain
    row = np.abs(np.diff(t["ea"])).max()
    assert row < 0.05 * 0.005
    # each leg stops (fix halt, checked every step) on the first step past its reversal: the
    # strain overshoots by at most one step's increment
    one_step = (np.abs(np.diff(t["ea"])) / np.diff(t["step"]).clip(min=1)).max() * (1 + 1e-6)
    assert 0.005 - row <= t["ea"].max() <= 0.005 + one_step
    assert -0.005 - one_step <= t["ea"].min() <= -0.005 + row
    # compression peaks: one per cycle
    peaks = np.flatnonzero((t["ea"][1:-1] > t["ea"][:-2]) & (t["ea"][1:-1] >= t["ea"][2:])
                           & (t["ea"][1:-1] > 0.004))
    assert len(peaks) == 3
    # the mean effective stress degrades over the cycles (docs/model.md §9)
    assert t["p"][-1] < 0.8 * t["p"][0]
    legs = np.loadtxt(runs / "cyclic" / "legs.txt", dtype=int)
    assert list(legs[:, 1]) == list(range(7))                    # 0->A, 5 half cycles, -A->0


@pytest.mark.parametrize("deck,cell", [(d, c) for d in ("triaxial_undrained", "cyclic",
                                                         "triaxial_drained")
                                       for c in ("walls", "periodic")] + [("oedometer", "walls")])
def test_inertial_number_stays_at_target(runs, deck, cell):
    """Undrained, cyclic and drained (with its unload-reload loop), both cells, and the
    oedometer: the axial rate follows the current p' (fix tropdem/path, common/path.in)
    so that the measured inertial number (walls: fix tropdem/cell, largest true wall strain
    rate; periodic: the true axial rate of the box; d50, current p) stays at the target while
    p' falls to a fraction of p0 (undrained, cyclic) or rises above p0 (drained: a rate fixed
    at p0 gave I <= target only in engineering terms, its true rate grows as 1/(1 - eps_a);
    oedometer: a constant stress rate gave up to 8.5 x the target early in the loading, where
    the loose sample is soft). With the rate fixed at p0 it would grow as sqrt(p0/p') (x2
    here). Tolerance 1 %: the rate uses the p of the step before. The periodic cell (its
    default sample prepared on the way) keeps the volume (undrained, cyclic) or sigma_3 = p0
    (drained)."""
    run_deck(deck, runs, name=f"{deck}_{cell}_inum", cell=cell)
    t = thermo(runs / f"{deck}_{cell}_inum" / "thermo.txt")
    target = 2e-3                                                  # quick preset
    if deck == "oedometer":
        assert t["p"].max() > 9 * t["p"][0]                        # p' rises tenfold
        assert np.all(t["ex"] == 0.0) and np.all(t["ey"] == 0.0)
        hold = t["step"] >= np.loadtxt(runs / f"{deck}_{cell}_inum" / "legs.txt")[2, 0]
        assert t["inum"][hold].max() < target                     # the hold at p0: below it
    elif deck == "triaxial_drained":
        late = t["ea"] > 0.005
        for s in ("sxx", "syy"):
            assert np.abs(t[s][late] / 1e5 - 1).max() < 0.05, s
        assert t["p"].max() > 1.3 * t["p"][0]                      # p' rises a lot
    else:
        if cell == "periodic":
            assert np.abs(t["ev"]).max() < 1e-9
        assert t["p"].min() < 0.3 * t["p"][0]                      # p' falls a lot
    if cell == "periodic":
        # which phase carries the stress: no walls, so the coarse and fine contacts' partial
        # stresses (compute contact/phases over the box volume) make the whole virial stress
        # of the cell (compute tropdem/stress), p and q alike. Not to round-off: the virial is
        # of the step's force evaluation, the compute's forces those of the positions after
        # fix deform's remap at the end of the step (one step's strain increment: measured
        # 0.5e-4 to 3.7e-4 of p on the quick undrained test, 2026-12-22)
        assert np.all(t["pw"] == 0.0) and np.all(t["qw"] == 0.0)
        assert np.allclose(t["pc"] + t["pf"], t["p"], rtol=1e-3)
        assert np.allclose(t["qc"] + t["qf"], t["q"], rtol=0, atol=1e-3 * t["p"].max())
        assert np.allclose(t["spc"] + t["spf"], 1.0, atol=2e-6)
    later = t["step"] > 0                                          # the step-0 row: no motion yet
    assert t["inum"][later].max() <= 1.01 * target
    assert np.median(t["inum"][later]) == pytest.approx(target, rel=0.01)
    # the same from the strain path itself: true axial rate between thermo rows, the mean p'
    # (rows across a strain reversal excluded: there the path goes back and forth)
    s = summary(runs / f"{deck}_{cell}_inum" / "summary.json")
    d50_sqrt_rho = s["inertial_target"] / s["strain_rate"] * np.sqrt(s["p0"])   # rate at p0
    ea, p = t["ea"], t["p"]
    rate = np.abs(np.diff(ea) / np.diff(t["time"])) / (1 - 0.5 * (ea[1:] + ea[:-1]))
    inum = rate * d50_sqrt_rho / np.sqrt(0.5 * (p[1:] + p[:-1]))
    assert np.percentile(inum, 90) <= 1.02 * target
    assert np.median(inum) == pytest.approx(target, rel=0.03)
    if deck == "cyclic":
        assert t["cycle"][-1] == pytest.approx(3.0, abs=1e-3)
    elif deck == "oedometer":
        assert t["szz"][-1] == pytest.approx(1e5, rel=0.03)
    else:
        assert t["ea"][-1] == pytest.approx(0.05, abs=1e-5)      # stopped at ea_max
    if deck == "triaxial_drained":
        # the loop at 2 % (quick preset): one leg up to it, one down by loop_depth 0.4 %, one up
        # to ea_max, each stopped on the first step past its end (legs.txt: the start steps)
        legs = np.loadtxt(runs / f"{deck}_{cell}_inum" / "legs.txt", dtype=int)
        assert list(legs[:, 1]) == [0, 1, 2]
        row = np.abs(np.diff(ea)).max()
        one_step = (np.abs(np.diff(ea)) / np.diff(t["step"]).clip(min=1)).max() * (1 + 1e-6)
        top, bottom = ea[t["step"] <= legs[1, 0]].max(), ea[t["step"] >= legs[1, 0]].min()
        assert 0.02 - row <= top <= 0.02 + one_step
        assert 0.016 - one_step <= bottom <= 0.016 + row
        assert np.all(np.diff(ea[t["step"] >= legs[2, 0]]) > 0)   # reloads to the end


def leg_starts(stdout):
    """fix tropdem/path's log lines: {leg: {"step", "eps_a", "p'", "sigma_v", "time"}}."""
    out = {}
    for m in re.finditer(r"fix tropdem/path: leg (\d+) of \d+ starts at step (\d+): eps_a (\S+), "
                         r"p' (\S+) Pa, sigma_v (\S+) Pa, time (\S+) s", stdout):
        k, step, ea, p, sv, t = m.groups()
        out[int(k)] = {"step": int(step), "eps_a": float(ea), "p'": float(p),
                       "sigma_v": float(sv), "time": float(t)}
    return out


def test_oedometer_lateral_strain_zero_and_k0(runs):
    proc = run_deck("oedometer", runs)
    t = thermo(runs / "oedometer" / "thermo.txt")
    assert np.all(t["ex"] == 0.0) and np.all(t["ey"] == 0.0)
    loading = (t["szz"] > 3e5) & (np.gradient(t["szz"]) > 0)
    assert loading.sum() > 10
    k0 = t["k0"][loading]
    assert np.all((k0 > 0) & (k0 < 1))
    # loaded until p' = oedo_max (quick preset 1 MPa; -var oedo_on p, the paper's Fig. 15 axis),
    # within one thermo row, then unloaded back to p0 = 100 kPa
    k = int(np.argmax(t["szz"]))
    assert t["p"].max() == pytest.approx(1e6, rel=0.02)
    assert t["szz"][k] > 1.2e6                                    # sigma_v > p' (K0 < 1)
    assert t["szz"][-1] == pytest.approx(1e5, rel=0.03)
    # the unloading began on the first step with p' >= oedo_max, the hold with sigma_v <= p0
    legs = leg_starts(proc.stdout)
    assert sorted(legs) == [1, 2]
    assert 1e6 <= legs[1]["p'"] < 1.01e6 and legs[2]["sigma_v"] <= 1e5
    # over-consolidated after unloading: K0 above its normally consolidated value
    assert t["k0"][-1] > t["k0"][k]
    s = summary(runs / "oedometer" / "summary.json")
    assert s["oedo_on"] == "p" and s["oedo_max"] == pytest.approx(1e6)


def test_oedometer_on_sigma_v(runs):
    """-var oedo_on sv: the axial stress itself reaches oedo_max; a bad value is an ERROR."""
    proc = run_deck("oedometer", runs, name="oedo_sv", oedo_on="sv", oedo_max=5e5)
    t = thermo(runs / "oedo_sv" / "thermo.txt")
    assert t["szz"].max() == pytest.approx(5e5, rel=0.05) and t["p"].max() < 4.5e5   # K0 < 1
    # the loading stops on the first step with the measured sigma_v >= oedo_max (the unloading
    # leg's start, fix tropdem/path's log line)
    rev = leg_starts(proc.stdout)[1]
    assert 5e5 <= rev["sigma_v"] < 1.002 * 5e5
    proc = run_deck("oedometer", runs, name="oedo_bad", oedo_on="q", check=False)
    assert proc.returncode != 0 and "ERROR: -var oedo_on q" in proc.stdout
    # a loading that does not reach oedo_max by the step limit (3 oedo_strain at the floor
    # rate; the quick sample needs 0.185) stops with an ERROR naming oedo_strain
    proc = run_deck("oedometer", runs, name="oedo_short", oedo_strain=0.001, check=False)
    assert proc.returncode == 2
    assert "ERROR: oedo_short: leg 0 did not reach its end" in proc.stdout
    assert "-var oedo_strain" in proc.stdout


@pytest.mark.parametrize("cell", ["walls", "periodic"])
def test_resume_after_kill_gives_the_same_final_state(runs, cell):
    """Kill a drained test after its last checkpoint (every 1500 steps here: 9000 of about
    10000 at dtfactor 0.4, in the last of its three legs, legs.txt), resume it: no row or frame
    is lost or written twice and the final state is that of an uninterrupted run.

    A restarted LAMMPS run rebuilds its neighbour lists at set-up, so forces are summed in
    another order: the continuation is exact to the printed digits for ~2000-3000 steps (2808
    measured from step 18000 on the reused quick sample), then that round-off grows
    chaotically (faster with Cundall damping, whose sign(v) flips on it). The test therefore
    runs without local damping and kills near the end."""
    opts = {"damping": 0, "ckpt_every": 1500, "cell": cell}
    ref, killed = f"drained_ref_{cell}", f"drained_killed_{cell}"
    run_deck("triaxial_drained", runs, name=ref, **opts)
    nsteps = summary(runs / ref / "summary.json")["steps"]
    last_ckpt = (nsteps - 1) // 1500 * 1500
    legs = np.loadtxt(runs / ref / "legs.txt", dtype=int)
    assert last_ckpt > legs[-1, 0]                    # the checkpoint is in the last leg
    cmd = deck_cmd("triaxial_drained", runs, name=killed, **opts)
    proc = subprocess.Popen(cmd, cwd=runs.parent, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT,
                            env=engine_env({"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}),
                            start_new_session=True)
    rundir = runs / killed
    deadline = time.time() + 300
    # kill once the checkpoint is complete: the run has written a thermo row after it (a kill
    # while it is being written would resume from the one before, too far back to compare)
    def rows_after(step):
        path = rundir / "thermo.txt"
        lines = path.read_text().splitlines() if path.exists() else []
        return any(ln.split()[0].isdigit() and int(ln.split()[0]) > step for ln in lines[1:] if ln)
    while time.time() < deadline and not ((rundir / f"ckpt.{last_ckpt}.restart").exists()
                                          and rows_after(last_ckpt)):
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (rundir / "summary.json").exists(), "the run finished before the kill"
    killed_rows = len(thermo(rundir / "thermo.txt")["step"])
    run_deck("triaxial_drained", runs, name=killed, resume="yes", **opts)
    a = thermo(runs / ref / "thermo.txt")
    b = thermo(rundir / "thermo.txt")
    assert killed_rows < len(b["step"])
    assert np.array_equal(a["step"], b["step"]), "rows lost or duplicated"
    # periodic cell: the set-up of a run (here the resumed one) evaluates the contact forces
    # without the box's affine relative velocity (pair granular/tropdem: the box change is
    # counted from the next step on), so the resumed rows depart at once by a little: measured
    # 1.5e-5 of sigma_xx, 2.7e-5 of q (the wall cell: to the printed digits)
    tol = 1e-6 if cell == "walls" else 3e-4
    for c in ("ea", "sxx", "szz", "q", "e"):
        assert np.allclose(b[c], a[c], rtol=tol, atol=1e-9 * np.abs(a[c]).max()), c
    frames_a = sorted(p.name for p in (runs / ref).glob("*.dump"))
    frames_b = sorted(p.name for p in rundir.glob("*.dump"))
    assert frames_a == frames_b
    assert np.array_equal(np.loadtxt(rundir / "legs.txt", dtype=int), legs)
    sa, sb = summary(runs / ref / "summary.json"), summary(rundir / "summary.json")
    assert sb["steps"] == sa["steps"]
    assert sb["q"] == pytest.approx(sa["q"], rel=tol)


def test_cyclic_resume_continues_the_leg_of_the_checkpoint(runs):
    """Cyclic (wall cell) runs leg by leg (one run per strain reversal, legs.txt): killed
    after the checkpoint at step 12000 (mid-test at dtfactor 0.4), -var resume yes continues that leg, so
    every leg is run once, no row is lost or written twice and the test ends after 3 cycles."""
    cmd = deck_cmd("cyclic", runs, name="cyclic_killed")
    proc = subprocess.Popen(cmd, cwd=runs.parent, stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT,
                            env=engine_env({"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"}),
                            start_new_session=True)
    rundir = runs / "cyclic_killed"
    deadline = time.time() + 300
    while time.time() < deadline and not (rundir / "ckpt.12000.restart").exists():
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (rundir / "summary.json").exists(), "the run finished before the kill"
    run_deck("cyclic", runs, name="cyclic_killed", resume="yes")
    legs = np.loadtxt(rundir / "legs.txt", dtype=int)
    assert list(legs[:, 1]) == list(range(7)) and np.all(np.diff(legs[:, 0]) > 0)
    t = thermo(rundir / "thermo.txt")
    assert np.all(np.diff(t["step"]) > 0)
    assert t["cycle"][-1] == pytest.approx(3.0, abs=1e-3)
    assert t["ea"].max() == pytest.approx(0.005, rel=0.01)
    assert np.all(np.diff(t["cycle"]) >= -1e-9)                 # the strain path only grows


@pytest.mark.parametrize("deck, var, value, words", [
    ("triaxial_drained", "p0", "-100e3", "p0"),
    ("cyclic", "amplitude", "0", "amplitude"),
    ("triaxial_drained", "preset", "huge", "preset"),
    ("triaxial_drained", "sample", "no_such_sample", "does not exist"),
    ("cyclic", "cell", "box", "cell"),
    ("triaxial_drained", "phase", "mixed", "phase"),
    ("triaxial_drained", "dtfactor", "0", "dtfactor"),
    ("cyclic", "ramp", "-1", "ramp"),
    ("prepare", "dtfactor_prep", "-0.2", "dtfactor_prep"),
])
def test_bad_var_stops_early_with_a_message(tmp_path, deck, var, value, words):
    t0 = time.time()
    proc = run_deck(deck, tmp_path / "runs", check=False, **{var: value})
    assert proc.returncode != 0
    errors = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert errors and words in errors[0] and var in errors[0], proc.stdout[-2000:]
    assert time.time() - t0 < 20
    assert "Setting up Verlet run" not in proc.stdout


def test_mu_c_search_reaches_target_void_ratio(tmp_path):
    """-var target_e: bisection on the compaction friction until |e - target| < e_tol; each
    trial is reported in mu_search.txt and the summary records the friction used."""
    runs = tmp_path / "runs"
    run_deck("prepare", runs, target_e=0.95, e_tol=0.01)
    s = summary(sample_base(runs).with_suffix(".json"))
    base = sample_base(runs)
    trials = (base.with_name(base.name + "_prep") / "mu_search.txt").read_text()
    assert trials.count("mu_c search: trial") >= 2
    # the trial's e is measured after the hold at Table 2 friction: it is the sample's e
    assert abs(s["e"] - 0.95) < 0.01
    assert 0 < s["mu_comp"] < 0.4


def _trials(path, key):
    """(mu_comp tried, e measured) of each line of mu_search.txt:
    'mu_c search: trial 1 mu_comp 0.4 -> e = 1.045 (target 1.07)'"""
    out = []
    for ln in path.read_text().splitlines():
        w = ln.split()
        out.append((float(w[w.index(key) + 1]), float(w[w.index("->") + 3])))
    return out


def test_target_e_looser_than_mu_comp_04(tmp_path):
    """A void ratio looser than mu_comp = 0.4 gives (quick: e = 1.046): the bracket on the
    compaction friction moves up from mu_c (doubling) until it holds the target, then bisects."""
    runs = tmp_path / "runs"
    target = 1.07
    run_deck("prepare", runs, target_e=target, e_tol=0.01)
    s = summary(sample_base(runs).with_suffix(".json"))
    trials = _trials(sample_base(runs).with_name(sample_base(runs).name + "_prep") / "mu_search.txt", "mu_comp")
    assert trials[0][0] == 0.4 and trials[0][1] < target - 0.01     # mu_c alone is too dense
    assert any(mu > 0.4 for mu, _ in trials)
    assert abs(s["e"] - target) < 0.01 and s["mu_comp"] > 0.4
    assert s["target_e"] == target


def test_target_e_unreachable_stops_with_an_error(tmp_path):
    proc = run_deck("prepare", tmp_path / "runs", check=False, target_e=1.5, mu_max=1)
    assert proc.returncode == 2
    errors = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert errors and "target_e" in errors[0] and "mu_max = 1" in errors[0], proc.stdout[-2000:]
    assert not list((tmp_path / "runs" / "samples").glob("*.restart"))


def test_target_fine_reaches_the_fine_share(tmp_path):
    """-var target_fine: the number of overlapping pairs at generation is searched (bracket up
    from `overlaps`, then bisection) until the fine share of the contacts of the sample is the
    target within fine_tol; each trial is logged in fine_search.txt."""
    runs = tmp_path / "runs"
    target = 0.85                 # quick default (120 overlaps): 0.775
    run_deck("prepare", runs, target_fine=target, fine_tol=0.01)
    s = summary(sample_base(runs).with_suffix(".json"))
    lines = (sample_base(runs).with_name(sample_base(runs).name + "_prep") / "fine_search.txt").read_text().splitlines()
    assert len(lines) >= 2 and "overlaps 120 fraction 0.30 ->" in lines[0]
    assert abs(s["fine_fraction"] - target) < 0.01
    assert s["overlaps"] < 120 and s["target_fine"] == target
    last = lines[-1].split()
    assert int(last[last.index("overlaps") + 1]) == s["overlaps"]


def test_target_fine_limit_on_an_unplaceable_count_prepares_the_closest_trial(tmp_path):
    """fine_trials 2, target 0.70 (quick): trial 1 (120 pairs) gives 0.775, trial 2 (200) cannot
    be placed and is the last: the search keeps 120, the closest trial that ran, with a WARNING,
    and the deck generates it again (its state is gone): the sample is trial 1's."""
    runs = tmp_path / "runs"
    proc = run_deck("prepare", runs, target_fine=0.70, fine_tol=0.01, fine_trials=2)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("fine search: trial")]
    assert len(lines) == 2 and "overlaps 120 fraction 0.30 -> fine share" in lines[0] and "not placed" in lines[1]
    first = float(lines[0].split("fine share ")[1].split()[0])
    warn = [ln for ln in proc.stdout.splitlines() if ln.startswith("WARNING")]
    assert len(warn) == 1 and "tropdem_search share: 2 trials" in warn[0] and "keeping trial 120" in warn[0]
    s = summary(sample_base(runs).with_suffix(".json"))
    assert s["overlaps"] == 120 and s["fine_fraction"] == pytest.approx(first, abs=5e-7)


def test_target_fine_by_fraction_then_target_e(tmp_path):
    """fine_knob fraction: the cloud's solid fraction is searched (quick preset: 0.30 gives
    0.775, a denser cloud more coarse contacts), the overlaps stay; then target_e searches
    mu_comp, its first trial the fine search's last state (the same e, not compacted again)."""
    runs = tmp_path / "runs"
    run_deck("prepare", runs, target_fine=0.765, fine_tol=0.01, fine_knob="fraction", target_e=0.9)
    base = sample_base(runs)
    s = summary(base.with_suffix(".json"))
    prep = base.with_name(base.name + "_prep")
    fine = (prep / "fine_search.txt").read_text().splitlines()
    mu = (prep / "mu_search.txt").read_text().splitlines()
    assert len(fine) >= 2 and "overlaps 120 fraction 0.3 ->" in fine[0]
    last = fine[-1].split()
    assert last[last.index("overlaps") + 1] == "120" and float(last[last.index("fraction") + 1]) > 0.30
    assert abs(float(last[last.index("share") + 1]) - 0.765) < 0.01
    assert s["fraction"] == pytest.approx(float(last[last.index("fraction") + 1])) and s["overlaps"] == 120
    e_fine = float(last[last.index("e") + 2])
    assert "mu_comp 0.4 ->" in mu[0] and float(mu[0].split("e = ")[1].split()[0]) == pytest.approx(e_fine, abs=1e-4)
    assert abs(s["e"] - 0.9) < 0.01


@pytest.mark.parametrize("cell", ["walls", "periodic"])
def test_compaction_at_a_lower_pressure_then_loaded_is_looser(tmp_path, cell):
    """-var p_comp: compacted at 20 kPa (mu_comp 0.4), then loaded to p0 = 100 kPa at Table 2
    friction: the same cloud ends looser than compacted at p0 (quick preset, walls: e 1.088
    against 1.046; periodic 0.907 against 0.892), at p0, its p_comp recorded and in its key."""
    direct, low = tmp_path / "direct", tmp_path / "low"
    run_deck("prepare", direct, cell=cell)
    proc = run_deck("prepare", low, cell=cell, p_comp=20e3)
    d = summary(sample_base(direct, cell=cell).with_suffix(".json"))
    lo = summary(sample_base(low, cell=cell).with_suffix(".json"))
    comp = [ln for ln in proc.stdout.splitlines() if ln.startswith("compaction done")]
    assert len(comp) == 1 and abs(float(comp[0].split("p = ")[1].split()[0]) - 20e3) < 0.1 * 20e3
    assert lo["p_comp"] == 20e3 and d["p_comp"] == 0
    assert abs(lo["p"] - 1e5) < 0.1 * 1e5
    assert lo["e"] > d["e"] + 0.01
    assert sample_base(low, cell=cell).name != sample_base(direct, cell=cell).name


def test_fraction_outside_the_fine_search_range_is_an_error(tmp_path):
    proc = run_deck("prepare", tmp_path / "runs", check=False, target_fine=0.76, fine_knob="fraction",
                    fraction_max=0.25)
    assert proc.returncode == 2
    errors = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert errors and "-var fraction 0.30" in errors[0] and "fraction_max" in errors[0], proc.stdout[-2000:]


@pytest.mark.parametrize("var, value", [("target_fine", 1.2), ("target_fine", -0.1), ("target_e", -1)])
def test_bad_targets_stop_early(tmp_path, var, value):
    proc = run_deck("prepare", tmp_path / "runs", check=False, **{var: value})
    assert proc.returncode == 2
    errors = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert errors and var in errors[0], proc.stdout[-2000:]
    assert "Setting up Verlet run" not in proc.stdout


def test_target_fine_unplaceable_counts_narrow_the_search(tmp_path):
    """A count of overlapping pairs that the packing cannot place (quick preset: 200 at fraction
    0.30) is not an ERROR of tropdem_packing: the search stays below it. A target the placeable
    counts do not reach (0.70: the quick packings give 0.76-0.80 from 120 pairs up) ends in an
    ERROR that names the fine shares the trials met and the largest count in reach."""
    runs = tmp_path / "runs"
    proc = run_deck("prepare", runs, check=False, target_fine=0.70, fine_tol=0.01)
    assert proc.returncode == 2
    errors = [ln for ln in proc.stdout.splitlines() if ln.startswith("ERROR")]
    assert errors and "target_fine 0.7" in errors[0] and "fine shares" in errors[0], proc.stdout[-3000:]
    assert "tropdem_packing" not in errors[0]
    # the trials as printed (a failed preparation removes its _prep folder and its trial log)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("fine search: trial")]
    unplaced = [int(ln.split()[ln.split().index("overlaps") + 1]) for ln in lines if "not placed" in ln]
    placed = [int(ln.split()[ln.split().index("overlaps") + 1]) for ln in lines if "fine share" in ln]
    assert unplaced and placed and max(placed) < min(unplaced)
    shares = [float(ln.split()[ln.split().index("share") + 1]) for ln in lines if "fine share" in ln]
    lo, hi = (float(w) for w in errors[0].split("fine shares ")[1].split(" with")[0].split(" to "))
    assert lo == pytest.approx(min(shares), abs=1e-5) and hi == pytest.approx(max(shares), abs=1e-5)
    assert not list((runs / "samples").glob("*.restart"))
