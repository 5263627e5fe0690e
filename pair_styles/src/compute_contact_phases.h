/* -*- c++ -*- ----------------------------------------------------------
   tropdem — compute contact/phases: global vector for thermo output
     [1] coarse contacts (touching)   [2] fine contacts (touching)
     [3] fine attraction-only contacts (0 < gap < D0)   [4] registered coarse pairs
     [5] 1 while the registry is recording, else 0
   Counts are those of the last force evaluation of pair_style granular/tropdem.
------------------------------------------------------------------------- */
#ifndef TROPDEM_COMPUTE_CONTACT_PHASES_H
#define TROPDEM_COMPUTE_CONTACT_PHASES_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeContactPhases : public Compute {
 public:
  ComputeContactPhases(class LAMMPS *, int, char **);
  ~ComputeContactPhases() override;
  void init() override;
  void compute_vector() override;

 private:
  class PairGranularTropdem *pair;
};

}    // namespace LAMMPS_NS

#endif
