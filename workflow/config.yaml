# tropdem — the paper's figure groups as runs of the decks (workflow/Snakefile).
# Every value is a deck variable (-var NAME VALUE, decks/README.md). A value may depend on the
# preset: {paper: X, quick: Y}; a preset without an entry leaves the deck's own value.
# Figure numbers and claims: docs/model.md §7 (Table 1) and §9 (the claims table: which runs each
# claim needs, its tolerance; validation/report.py computes the verdicts from it).

# fidelity levels: the same runs; paper and fast differ only in the inertial number.
# seeds: how many of `seeds: values` the level runs (default: all)
levels:
  paper: {preset: paper, inertial: 1.0e-4, out: validation/paper, seeds: 1}
  fast:  {preset: paper, inertial: 1.0e-3, out: validation}
  quick: {preset: quick, out: runs/quick/validation, seeds: 1}     # the decks' quick preset (tests)

# seeds of the generated packing (-var seed): the groups listed are prepared and run on each
# (their claims compare runs, and the sample-to-sample scatter is as large as several of their
# margins); the other groups on the first seed only. Verdicts on the seed means with their
# spread (docs/model.md §9). The first seed's samples and runs keep the plain names
# (runs/paper/fast_drained_mixture), the others get _s<seed> (fast_drained_mixture_s777,
# samples/mix_e071_s777).
seeds:
  values: [12345, 777, 4242]
  groups: ["5", "7", "10", "13", "16", "17", "19"]

# lab-test variables the quick level leaves to the quick preset (its short paths)
quick_keeps_preset: [ea_max, loop1, loop2, loop3, loop_depth, cycles, oedo_max, oedo_strain]

lmp: .venv/bin/lmp                 # or e.g. "srun .venv/bin/lmp" / "mpirun -np 4 .venv/bin/lmp"
post: .venv/bin/tropdem-post
python: .venv/bin/python

# prepared samples (decks/prepare.in); the lab runs inherit these variables (phase, p0, f0 ...)
samples:
  # Fig. 5: fine share of the contacts vs the overlapping pairs at generation (mu_comp 0.4)
  ov0500: {overlaps: {paper: 500, quick: 20}}
  ov1000: {overlaps: {paper: 1000, quick: 50}}
  ov1500: {overlaps: {paper: 1500, quick: 80}}
  ov2000: {overlaps: {paper: 2000, quick: 120}}
  #
  # The mixture samples: 2000 overlapping pairs, the most of the Fig. 5 series. With the paper
  # preset's registry (PFC's contact list, docs/model.md §6) the overlaps hardly move the fine
  # share, the generation fraction does: mix_e071 searches the fraction for the paper's 71 %
  # (Fig. 8, manuscript lines 255-256; target_fine, fine_knob fraction of the paper preset) on
  # each seed, then mu_comp for e = 0.71 (first trial 0.23: the friction the fraction 0.35 gave
  # e = 0.71 with on seeds 12345, 777, 4242, validation/skeleton.md). Every other mixture sample
  # is made from its seed's mix_e071 cloud (cloud_of: the overlaps and fraction its
  # preparation used, read from its .json). (Measured with the earlier `touched` rule at
  # N = 1000-2000: validation/fine_share.md.)
  # Table 1 drained, e = 0.71
  mix_e071:    {overlaps: {paper: 2000}, target_fine: {paper: 0.71}, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}}
  # Fig. 7's pure samples: the paper gives e = 0.71 for the mixture only (Table 1, lines
  # 263-264), and the void ratio "is controlled by changing the friction coefficient during the
  # compaction" (line 209): the all-coarse and all-fine samples are made from the mixture's
  # generated cloud (same seed, overlaps and fraction) with the mixture's compaction friction
  # (compaction_of: the overlaps, fraction and mu_comp its preparation used, its .json);
  # their e is what that gives, reported (measured at paper size, d272220: coarse 0.599, fine 0.751)
  coarse_mix:  {phase: coarse, compaction_of: mix_e071}
  fine_mix:    {phase: fine, compaction_of: mix_e071}
  # Fig. 13, the second reading: the mixture prepared with the fine contacts' mu_r = 0.05
  mix_e071_mur005: {cloud_of: mix_e071, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}, mur_f: 0.05}
  # Figs. 10-11: three F0/D0 combinations (the paper does not list them; ours: half, Table 2,
  # double), e = 0.71, the same overlaps as the mixture (the fine share is what F0/D0 change)
  f0d0_half:   {cloud_of: mix_e071, f0: 0.75, d0: 0.25e-3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}}
  f0d0_table2: {cloud_of: mix_e071, f0: 1.5, d0: 0.5e-3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}}
  f0d0_double: {cloud_of: mix_e071, f0: 3.0, d0: 1.0e-3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}}
  # Fig. 15: oedometer, real e 1.06 and 1.51 through the factor 1.6 of Table 1; loaded until
  # p' = oedo_max (3 MPa: the paper compares up to p' = 3 MPa), unloaded to p0
  oedo_e066: {cloud_of: mix_e071, target_e: {paper: 0.6625}}
  # (real 1.51 -> 0.944 cannot be made at paper size: compaction at 100 kPa with mu_comp
  # 0.4 / 0.8 / 1.6 / 3.2 / 6.4 gives e = 0.903 / 0.896 / 0.879 / 0.895 / 0.890, measured at
  # commit 0331a47; the looser sample is the preset's compaction, mu_comp 0.4, e = 0.903)
  oedo_e090: {cloud_of: mix_e071}
  # Fig. 16: drained, e = 0.71, three confining pressures (the paper does not list them; ours)
  mix_e071_p200: {cloud_of: mix_e071, p0: 200e3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}}
  # at 400 kPa the sample is the preset's compaction (mu_comp 0.4): with the touched rule at
  # fraction 0.30 (commit bba418d) mu_comp 0.4 / 0.8 / 1.6 / 3.2 / 6.4 gave e = 0.694 / 0.688 /
  # 0.686 / 0.682 / 0.695 (the soft fine contacts, E_f = 30 MPa, close the packing whatever the
  # compaction friction); with the mixture's cloud now, e = 0.707 (seed 12345, ecb21fd), and
  # compaction at 50 kPa then loading to 400 kPa (-var p_comp) gives 0.705 / 0.695 (mu_comp
  # 0.4 / 1.6): group 16's notes
  mix_p400:      {cloud_of: mix_e071, p0: 400e3}
  # Figs. 17-18: undrained at 100, 300, 510 kPa; Fig. 17 e = 0.69, Fig. 18 e = 0.82 (Table 1
  # gives 0.66-0.82; the second void ratio is our choice). Compaction at p0 with mu_comp 0.4
  # gives e = 0.903 at 100 kPa and 0.694 at 400 kPa (measured, paper size), and a larger
  # mu_comp does not loosen the packing at 400 kPa (mix_p400 above): 0.69 cannot be made at
  # 510 kPa, nor 0.82 at 300 and 510 kPa. Those samples are the preset's compaction (mu_comp
  # 0.4) at their p0, and the looser series has no 300 / 510 kPa runs (the same samples).
  und_e069_p100: {cloud_of: mix_e071, p0: 100e3, target_e: {paper: 0.69}}
  und_e069_p300: {cloud_of: mix_e071, p0: 300e3, target_e: {paper: 0.69}}
  und_p510:      {cloud_of: mix_e071, p0: 510e3}
  und_e082_p100: {cloud_of: mix_e071, p0: 100e3, target_e: {paper: 0.82}}
  # Figs. 19-20: cyclic, e = 0.62, 100 kPa
  cyc_e062: {cloud_of: mix_e071, target_e: {paper: 0.62}}

  # issue 26 item 4 (validation/skeleton.md, not a figure group): the mixture samples under the
  # earlier registry rule (every pair that touched), the same clouds (seed, overlaps, fraction)
  mix_e071_touched:        {cloud_of: mix_e071, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}, registry_rule: touched}
  mix_e071_mur005_touched: {cloud_of: mix_e071, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}, registry_rule: touched, mur_f: 0.05}
  f0d0_half_touched:   {cloud_of: mix_e071, f0: 0.75, d0: 0.25e-3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}, registry_rule: touched}
  f0d0_double_touched: {cloud_of: mix_e071, f0: 3.0, d0: 1.0e-3, mu_comp: {paper: 0.23}, target_e: {paper: 0.71}, registry_rule: touched}

# lab runs: sample, deck, test variables (on top of the sample's), a label for the figures
runs:
  drained_mixture: {sample: mix_e071, deck: triaxial_drained, label: mixture,
                    vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  drained_coarse:  {sample: coarse_mix, deck: triaxial_drained, label: all coarse,
                    vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  drained_fine:    {sample: fine_mix, deck: triaxial_drained, label: all fine,
                    vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  f0d0_half:   {sample: f0d0_half, deck: triaxial_drained, label: "F0 0.75 N, D0 0.25 mm",
                vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  f0d0_table2: {sample: f0d0_table2, deck: triaxial_drained, label: "F0 1.5 N, D0 0.5 mm",
                vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  f0d0_double: {sample: f0d0_double, deck: triaxial_drained, label: "F0 3 N, D0 1 mm",
                vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  mur_037: {sample: mix_e071, deck: triaxial_drained, label: "fine mu_r 0.37",
            vars: {ea_max: 0.50, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.37}}
  mur_005: {sample: mix_e071, deck: triaxial_drained, label: "fine mu_r 0.05 (switched)",
            vars: {ea_max: 0.50, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  mur_005_prep: {sample: mix_e071_mur005, deck: triaxial_drained, label: "fine mu_r 0.05 (prepared)",
                 vars: {ea_max: 0.50, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  oedo_e066: {sample: oedo_e066, deck: oedometer, label: "e0 0.66 (real 1.06)", vars: {oedo_max: 3.0e6}}
  oedo_e090: {sample: oedo_e090, deck: oedometer, label: "e0 0.90 (real 1.44)", vars: {oedo_max: 3.0e6}}
  drained_p100: {sample: mix_e071, deck: triaxial_drained, label: "100 kPa",
                 vars: {ea_max: 0.20, loop1: 0.05, loop2: 0.10, loop3: 0.15}}
  drained_p200: {sample: mix_e071_p200, deck: triaxial_drained, label: "200 kPa",
                 vars: {ea_max: 0.20, loop1: 0.05, loop2: 0.10, loop3: 0.15}}
  drained_p400: {sample: mix_p400, deck: triaxial_drained, label: "400 kPa (preset compaction)",
                 vars: {ea_max: 0.20, loop1: 0.05, loop2: 0.10, loop3: 0.15}}
  # undrained to eps_a = 30 %: at 20 % the 510 kPa run's q/p' still rose (1.17 / 1.34 / 1.43 at
  # 10 / 15 / 20 %); the claims test that each end is steady over the last 5 % (docs/model.md §9)
  und_e069_p100: {sample: und_e069_p100, deck: triaxial_undrained, label: "e 0.69, 100 kPa", vars: {ea_max: 0.30}}
  und_e069_p300: {sample: und_e069_p300, deck: triaxial_undrained, label: "e 0.69, 300 kPa", vars: {ea_max: 0.30}}
  und_p510:      {sample: und_p510, deck: triaxial_undrained, label: "510 kPa, mu_comp 0.4", vars: {ea_max: 0.30}}
  und_e082_p100: {sample: und_e082_p100, deck: triaxial_undrained, label: "e 0.82, 100 kPa", vars: {ea_max: 0.30}}
  cyc_a002: {sample: cyc_e062, deck: cyclic, label: "0.2 %", vars: {amplitude: 0.002, cycles: 50}}
  cyc_a005: {sample: cyc_e062, deck: cyclic, label: "0.5 %", vars: {amplitude: 0.005, cycles: 50}}
  cyc_a010: {sample: cyc_e062, deck: cyclic, label: "1 %", vars: {amplitude: 0.010, cycles: 50}}

  # issue 26 item 4 (validation/skeleton.md): drained 100 kPa to 20 % on both registry rules; with
  # drained_mixture, f0d0_half and f0d0_double (the paper preset's rule) they make its table
  skel_mur005:      {sample: mix_e071, deck: triaxial_drained, label: "fine mu_r 0.05 (switched)",
                     vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  skel_mur005_prep: {sample: mix_e071_mur005, deck: triaxial_drained, label: "fine mu_r 0.05 (prepared)",
                     vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  skel_touched:     {sample: mix_e071_touched, deck: triaxial_drained, label: "touched",
                     vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  skel_touched_mur005:      {sample: mix_e071_touched, deck: triaxial_drained, label: "touched, fine mu_r 0.05 (switched)",
                             vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  skel_touched_mur005_prep: {sample: mix_e071_mur005_touched, deck: triaxial_drained, label: "touched, fine mu_r 0.05 (prepared)",
                             vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1, mur_f: 0.05}}
  skel_touched_f0d0_half:   {sample: f0d0_half_touched, deck: triaxial_drained, label: "touched, F0 0.75 N, D0 0.25 mm",
                             vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}
  skel_touched_f0d0_double: {sample: f0d0_double_touched, deck: triaxial_drained, label: "touched, F0 3 N, D0 1 mm",
                             vars: {ea_max: 0.20, loop1: 1, loop2: 1, loop3: 1}}

# what the cheaper level costs in accuracy: this run at both levels, q and εv at these axial
# strains (validation/report.py levels; target `levels`: make paper LEVEL=paper FIG=levels runs
# the paper level's run; the report of either level has the comparison after the group's section)
compare_levels: {run: drained_mixture, group: "7", reference: paper, cheap: fast,
                 strains: [0.05, 0.10, 0.20]}

# figure groups: one workflow target each (make paper FIG=N, any figure of the group);
# `plots` are the figure kinds of the group (postprocess/tropdem_post/plots.py: KINDS), drawn
# with the runs overlaid by tropdem-post report (workflow/post.py); `sample_plot: X,Y` a figure
# of the group's samples, Y vs X of their .json (workflow/post.py SAMPLE_AXES)
groups:
  "5":  {title: "Fig. 5: fine share of the contacts vs overlapping pairs", figures: [5],
         samples: [ov0500, ov1000, ov1500, ov2000], runs: [], plots: [],
         sample_plot: "overlaps,fine_fraction"}
  "7":  {title: "Figs. 7-9: all coarse, all fine and mixture, drained 100 kPa to 20 %", figures: [7, 8, 9],
         runs: [drained_coarse, drained_fine, drained_mixture], plots: [q-ea, ev-ea, zm-ea, a-ea],
         notes: ["The fine share: the paper preset freezes PFC's contact list (extents, detection distance D0), and the mixture (mix_e071) searches the generated cloud's solid fraction for the paper's 71 % on each seed (target_fine 0.71, then target_e 0.71; validation/skeleton.md); the pure samples are made from the same cloud with the mixture's compaction friction. With the earlier rule (every pair that touched) at fraction 0.30 the fine share was 80 %."]}
  "10": {title: "Figs. 10-11: adhesion F0 and D0", figures: [10, 11],
         runs: [f0d0_half, f0d0_table2, f0d0_double], plots: [q-ea, ev-ea, e-logp, zm-ea]}
  "13": {title: "Figs. 13-14: rolling resistance of the fine contacts, to 50 %", figures: [13, 14],
         runs: [mur_037, mur_005_prep, mur_005], plots: [q-ea, a-ea], network: true,
         # the paper does not say whether mu_r = 0.05 was in force during the preparation: both
         # readings are run; the primary one is named before the runs. Switching it after the
         # preparation collapses the sample at the start (measured at paper size: eps_v +3.7 %
         # within 1 % of axial strain, q near 0), which the paper's Fig. 13 does not show; a
         # parametric study of a material parameter prepares each sample with its own value.
         readings: {prepared: mur_005_prep, switched: mur_005}, primary: prepared,
         notes: ["Run again at commit 6a32eb4 (2026-12-15 21:40-21:52 UTC), where the drained deck's axial rate follows the target I at the current p' (decks/README.md): the measured I is at most 1.0e-3 through both runs (292 953 and 320 096 steps to 50 %). The earlier runs at commit b71920c, whose rate was fixed from p0, reached I = 1.4e-3 and gave the same verdicts (q up to 46 % apart below 25 %; A_fine 0.066 vs A 0.078 at 50 %)."]}
  "15": {title: "Fig. 15: oedometer", figures: [15], runs: [oedo_e066, oedo_e090], plots: [e-logp, e-logsv, k0-sv],
         notes: ["The looser sample of the paper (real e 1.51, DEM 0.944 through the factor 1.6) cannot be made at paper size: compaction at 100 kPa with mu_comp 0.4 / 0.8 / 1.6 / 3.2 / 6.4 gives e = 0.903 / 0.896 / 0.879 / 0.895 / 0.890 (measured); the looser sample is the preset's compaction, e0 0.90 (real 1.44). The laboratory's path does not make it either (decks/prepare.in -var p_comp; commit ecb21fd, seed 12345's mixture cloud, 2026-12-22): compacted at 10 kPa with mu_comp 1.6 (e 1.256), then loaded to 100 kPa at Table 2 friction, e = 0.851, against 0.856 compacted at 100 kPa with mu_comp 0.4.",
                 "In the runs of 2026-12-15 (commits 0331a47, 7e22c89, bba418d) the looser sample's e-log p' curve fell from the first load step (no knee within the loading): it yields at once, OCR = 1, which the claims table counts as support of the OCR claim (docs/model.md §9, 15.ocr_denser) where the earlier report counted it as not reproduced."]}
  "16": {title: "Fig. 16: drained at e = 0.71 and three confining pressures", figures: [16],
         runs: [drained_p100, drained_p200, drained_p400], plots: [q-ea, ev-ea],
         notes: ["The paper does not state the three confining pressures; ours are 100, 200 and 400 kPa.",
                 "At 400 kPa the sample is the preset's compaction (mu_comp 0.4), not searched for e = 0.71: with the earlier registry rule (touched) at cloud fraction 0.30 it gave e = 0.694, and mu_comp 0.8 / 1.6 / 3.2 / 6.4 gave 0.688 / 0.686 / 0.682 / 0.695 (commit bba418d: the soft fine contacts close the packing whatever the compaction friction); with the mixture's cloud of the paper preset (extents, seed 12345's fraction 0.35) mu_comp 0.4 gives e = 0.707 (commit ecb21fd, 2026-12-22).",
                 "The laboratory's path does not loosen it (decks/prepare.in -var p_comp; commit ecb21fd, paper size, seed 12345's mixture cloud, 2026-12-22): compacted at 50 kPa (mu_comp 0.4: e 0.924; 1.6: e 1.152), then loaded isotropically to 400 kPa at Table 2 friction, e = 0.705 and 0.695, against 0.707 compacted at 400 kPa directly: at 400 kPa e does not depend on the path."]}
  "17": {title: "Figs. 17-18: undrained at 100, 300 and 510 kPa", figures: [17, 18],
         runs: [und_e069_p100, und_e069_p300, und_p510, und_e082_p100],
         plots: [q-p, q-ea],
         notes: ["Compaction at p0 gives e = 0.903 at 100 kPa and 0.694 at 400 kPa with mu_comp 0.4, and a larger mu_comp does not loosen the packing at 400 kPa (Fig. 16), so e = 0.69 cannot be made at 510 kPa (the 510 kPa sample is the preset's compaction, e = 0.664) nor 0.82 at 300 and 510 kPa: the looser series has its 100 kPa run only.",
                 "The three e = 0.66-0.69 runs end at M = 1.426-1.457 (spread 2 %); the looser e = 0.82 run at 1.580 makes the spread 10.4 %, just above the 10 % of the claim. At 20 % the 510 kPa run's q/p' still rises (1.17 / 1.34 / 1.43 at 10 / 15 / 20 %): not every run has reached its end state."]}
  "19": {title: "Figs. 19-20: cyclic undrained, 0.2, 0.5 and 1 %, 50 cycles", figures: [19, 20],
         runs: [cyc_a002, cyc_a005, cyc_a010], plots: [cyclic-q-p, cyclic-q-ea, du-n]}
