/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_search: the preparation's calibration searches (calibration.h,
   root_search.h),
     tropdem_search ID start X0 target T tol TOL min XMIN max XMAX slope +1|-1 [integer yes|no]
                    [trials N] [active yes|no]
     tropdem_search ID result X F
     tropdem_search ID fail X         (x could not be tried: x and above are out of reach)
   After each call the string variables ID_next (the trial to run; once done, the trial kept),
   ID_status (trial, done, unreachable), ID_trials, ID_xmax (the largest x still in reach) and,
   after the first result, ID_fmin and ID_fmax are set. A search that stalls (the bracket
   closed between neighbouring counts) or reaches N trials is done with a WARNING, keeping its
   last trial (after a fail: the closest to the target); active no: no search, done at once
   with X0 (as given) the one trial. The search's state lives in the plugin (it survives
   `clear`, which the trials use); a new start replaces it. Manual page:
   pair_styles/doc/tropdem_search.md.
------------------------------------------------------------------------- */
#ifndef TROPDEM_SEARCH_COMMAND_H
#define TROPDEM_SEARCH_COMMAND_H

#include "command.h"

namespace LAMMPS_NS {

class SearchCommand : public Command {
 public:
  SearchCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
