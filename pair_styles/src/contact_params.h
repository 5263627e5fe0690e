/* ----------------------------------------------------------------------
   tropdem — the coarse and fine parameter sets of one type pair and their pair_coeff syntax:
     coarse emod E kratio K mu M mur R [betan B betas B]
     fine   emod E kratio K mu M mur R f0 F d0 D [betan B betas B]
   Either block may be omitted; omitted keywords keep the seed paper's Table 2 values.
------------------------------------------------------------------------- */
#ifndef TROPDEM_CONTACT_PARAMS_H
#define TROPDEM_CONTACT_PARAMS_H

#include "contact_law.h"
#include "pointers.h"

namespace tropdem {

struct ParamPair {
  LawParams coarse, fine;
  const LawParams &of(int phase) const { return phase == PHASE_FINE ? fine : coarse; }
  // largest interaction range beyond contact of the two sets (m)
  double range() const { return coarse.range() > fine.range() ? coarse.range() : fine.range(); }
};

// Table 2 of the seed paper
ParamPair table2_defaults();

// Parse the keyword blocks of pair_coeff (after the two type arguments) into p.
// Errors name the offending keyword.
void parse_param_blocks(LAMMPS_NS::LAMMPS *lmp, const char *style, int narg, char **arg,
                        ParamPair &p);

}    // namespace tropdem

#endif
