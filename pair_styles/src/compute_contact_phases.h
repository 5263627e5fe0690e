/* -*- c++ -*- ----------------------------------------------------------
   tropdem — compute contact/phases: global vector of contact-network quantities of
   pair_style granular/tropdem per phase, for thermo output and sample summaries.
   TROPDEM_PHASE_VALUES below is the one source of the vector's order, names and meanings:
   the compute fills it by these indices, and tests/plugin/test_layouts.py checks the decks' c_ph[N]
   (thermo row, summaries) and the manual's table (doc/compute_contact_phases.md) against it.
   Computed from the pair's list and histories as they stand (the last force evaluation);
   both atoms of a contact must be in the group; each pair counted once over all ranks.
   Z_m: docs/model.md §8, Eqs. 12-13; anisotropy: Eq. 11. Partial stresses: docs/model.md §8,
   with the volume and the q of the cell's own stress (fix tropdem/cell, compute tropdem/stress).
------------------------------------------------------------------------- */
#ifndef TROPDEM_COMPUTE_CONTACT_PHASES_H
#define TROPDEM_COMPUTE_CONTACT_PHASES_H

#include "compute.h"

namespace tropdem {

// X(ID, name, unit, meaning), in the order of the vector (the manual's and c_ph[N]'s index is
// the position + 1); name: the thermo row's column where the decks write it
#define TROPDEM_PHASE_VALUES(X)                                                                \
  X(NC, "nc", "–", "coarse contacts (touching, g < 0)")                                        \
  X(NF, "nf", "–", "fine contacts (touching)")                                                 \
  X(NGAP, "ngap", "–", "fine attraction-only contacts (0 ≤ g < D0)")                           \
  X(NREG, "nreg", "–", "registered coarse pairs (registry size)")                              \
  X(RECORDING, "recording", "–", "1 while the registry records, else 0")                      \
  X(N, "n", "–", "particles N (in the group)")                                                 \
  X(NR, "nr", "–",                                                                             \
    "rattlers N_r: particles with 0 or 1 touching contact of any type: particle contacts of "  \
    "either phase and ball–wall contacts of fix tropdem/cell")                                 \
  X(Z, "z", "–", "coordination Z = 2 N_c / N, all contacts (Eq. 12)")                          \
  X(ZC, "zc", "–", "coordination Z, coarse contacts")                                          \
  X(ZF, "zf", "–", "coordination Z, fine contacts")                                            \
  X(ZM, "zm", "–",                                                                             \
    "mechanical coordination Z_m = 2 N_c / (N − N_r), all contacts (Eq. 13 as docs/model.md §8 " \
    "writes it)")                                                                              \
  X(ZMC, "zmc", "–", "mechanical coordination Z_m, coarse contacts")                           \
  X(ZMF, "zmf", "–", "mechanical coordination Z_m, fine contacts")                             \
  X(A, "a", "–",                                                                               \
    "anisotropy A = 3 (F_zz − F_h)/(F_zz + 2 F_h), F_h = (F_xx + F_yy)/2, of the fabric "      \
    "tensor F = ⟨n ⊗ n⟩ of the touching contacts, all contacts (Eq. 11)")                      \
  X(AC, "ac", "–", "anisotropy A, coarse contacts")                                            \
  X(AF, "af", "–", "anisotropy A, fine contacts")                                              \
  X(FINE_FRACTION, "fine_fraction", "–", "fine fraction of the touching contacts")         \
  X(PC, "pc", "Pa",                                                                            \
    "p of the coarse contacts: tr σ/3 of their partial Love–Weber stress σ = (1/V) Σ f ⊗ d "    \
    "(compression positive; V the cell's volume)")                                             \
  X(QC, "qc", "Pa", "q = σ_zz − (σ_xx + σ_yy)/2 of the coarse contacts' partial stress")        \
  X(PF, "pf", "Pa",                                                                            \
    "p of the fine contacts (touching and attraction-only: all that carry force)")            \
  X(QF, "qf", "Pa", "q of the fine contacts")                                                  \
  X(PW, "pw", "Pa",                                                                            \
    "p of the ball–wall contacts of fix tropdem/cell (its per-atom wall virial / V; 0 "       \
    "without the fix)")                                                                        \
  X(QW, "qw", "Pa", "q of the ball–wall contacts")                                             \
  X(SPC, "spc", "–", "share of p carried by the coarse contacts: pc/(pc + pf) (0 if pc + pf = 0)") \
  X(SQC, "sqc", "–", "share of q carried by the coarse contacts: qc/(qc + qf) (0 if qc + qf = 0)") \
  X(SPF, "spf", "–", "share of p carried by the fine contacts: pf/(pc + pf)")                  \
  X(SQF, "sqf", "–", "share of q carried by the fine contacts: qf/(qc + qf)")

enum PhaseValue {
#define TROPDEM_PHASE_ENUM(id, name, unit, meaning) PH_##id,
  TROPDEM_PHASE_VALUES(TROPDEM_PHASE_ENUM)
#undef TROPDEM_PHASE_ENUM
  NPHASE_VALUES
};
// all / coarse / fine of Z, Z_m and A are consecutive (the compute fills them in a loop)
static_assert(PH_ZC == PH_Z + 1 && PH_ZF == PH_Z + 2 && PH_ZMC == PH_ZM + 1 &&
                  PH_ZMF == PH_ZM + 2 && PH_AC == PH_A + 1 && PH_AF == PH_A + 2,
              "all, coarse, fine in this order");
// p, q of coarse, fine, walls and the shares are consecutive pairs (filled in a loop)
static_assert(PH_QC == PH_PC + 1 && PH_PF == PH_PC + 2 && PH_QF == PH_PC + 3 &&
                  PH_PW == PH_PC + 4 && PH_QW == PH_PC + 5 && PH_SQC == PH_SPC + 1 &&
                  PH_SPF == PH_SPC + 2 && PH_SQF == PH_SPC + 3,
              "p, q of coarse, fine, walls; shares of coarse, fine");

struct PhaseValueInfo {
  const char *name, *unit, *meaning;
};

inline constexpr PhaseValueInfo PHASE_VALUES[] = {
#define TROPDEM_PHASE_INFO(id, name, unit, meaning) {name, unit, meaning},
    TROPDEM_PHASE_VALUES(TROPDEM_PHASE_INFO)
#undef TROPDEM_PHASE_INFO
};
static_assert(sizeof(PHASE_VALUES) / sizeof(PHASE_VALUES[0]) == NPHASE_VALUES,
              "one PHASE_VALUES entry per PhaseValue");

}    // namespace tropdem

namespace LAMMPS_NS {

class ComputeContactPhases : public Compute {
 public:
  ComputeContactPhases(class LAMMPS *, int, char **);
  ~ComputeContactPhases() override;
  void init() override;
  void compute_vector() override;

 private:
  class PairGranularTropdem *pair;
  class Fix *cell;    // fix tropdem/cell (ball-wall contacts) or nullptr
};

}    // namespace LAMMPS_NS

#endif
