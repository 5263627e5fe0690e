# What was investigated for a claim of docs/model.md §9 that the runs do not reproduce:
# validation/report.py prints these under the claim in REPORT.md's section "Not reproduced, and
# what differs from the paper and why" whenever its verdict is not reproduced, within scatter
# or not measured (a claim reproduced does not show them). Keys are claim ids of the claims
# table (an unknown id is an ERROR); each text says what was tried, with its numbers, the
# commit or date it was measured at and where it is written down. What the runs do differently
# from the paper for a whole figure group (samples that cannot be made, values the paper does
# not give) is the group's `notes` in workflow/config.yaml, printed in the same section.
claims:
  5.fine_falls:
    - "Under the paper preset's registry rule (extents: PFC's contact list at the freeze, docs/model.md §6) the overlaps barely change the registry: 6 147 pairs at 1500 and 6 152 at 2000 overlapping pairs (seed 12345, validation/skeleton.md), and on three seeds (commit e160889, fast level, 2026-12-22, validation/sections/fig5.md) the fine share goes from 67.3 ± 0.83 % at 500 pairs to 69.8 ± 2.4 % at 2000, slightly up. With the earlier rule (every pair that touched) it fell with the overlaps (validation/fine_share.md). What moves the fine share under extents is the generated cloud's solid fraction (77.6 / 65.9 / 60.9 % at 0.30 / 0.40 / 0.45, validation/skeleton.md)."
  7.coarse_dilates:
    - "Two readings of Fig. 7's pure samples (issue 27): at e = 0.71 (the earlier protocol) the pure samples give none of the paper's ordering; made from the mixture's generated cloud (2000 overlapping pairs) with the mixture's compaction friction (mu_comp 0.225, the protocol of workflow/config.yaml), measured at paper size with the decks of d272220 (fast level, seed 12345): the all-coarse sample (e0 0.599) is the stiffest (q at 1 % 186 kPa, q_max 358 kPa) but dilates from εa ≈ 1.8 % (εv −2.9 % at 20 %), not from ≈ 11 %."
    - "On three calibrated seeds (fine share 70.5-72.5 %, e 0.707-0.712; commit e160889, fast level, 2026-12-22, validation/sections/fig7.md) the onset stays early: εa at the largest contraction 1.84 ± 0.44 %, εv recovered after it 2.66 ± 0.29 points (all-coarse e0 0.611 ± 0.009). The all-coarse sample is denser than the mixture (0.61 against 0.71: the same compaction friction without the soft fine contacts), which can explain an early dilation (not tested); the paper does not give its e."
  7.fines_ev_over_q:
    - "On three seeds (commit e160889, fast level, 2026-12-22): the mixture lies at about the same position between all coarse (0) and all fine (1) for the three quantities, s_εv 0.644 ± 0.049, s_q 0.663 ± 0.13, s_E 0.647 ± 0.063; one seed of three has s_εv above both. The fines move εv, q_max and the stiffness by about the same fraction of the coarse-fine range on these samples; the spread of s_q over the seeds (0.13) is larger than the differences. Nothing else was varied."
  13.mur_q_late:
    - "The paper does not say whether μ_r = 0.05 was in force during the preparation: both readings are run (workflow/config.yaml group 13, readings; primary: prepared, named before the runs). Switching it after the preparation collapses the sample at the start (measured at paper size: εv +3.7 % within 1 % of axial strain, q near 0)."
  13.mur_q_late_other:
    - "The other reading of Fig. 13 (see 13.mur_q_late): switching μ_r = 0.05 after the preparation collapses the sample at the start (measured at paper size: εv +3.7 % within 1 % of axial strain, q near 0), which the paper's Fig. 13 does not show."
  17.one_M:
    - "The undrained tests run to εa = 30 % (workflow/config.yaml runs und_*): at 20 % the 510 kPa run's q/p′ still rose (1.17 / 1.34 / 1.43 at 10 / 15 / 20 %); the claim tests that every end is steady over the last 5 % of εa."
