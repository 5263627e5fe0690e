/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_equilibrate: run in chunks until the packing is in equilibrium,
     tropdem_equilibrate every N max M ufr TOL p P PTOL [below NAME X]
   runs `run N` at most M times; after each chunk it stops when the unbalanced-force ratio
   (equal-style variable ufr) is below TOL, or no contact is left (variable ncontact), and the
   mean stress (variable p) is within PTOL x P of P (P = 0: no stress condition). With below,
   it also stops when the equal-style variable NAME is below X (a search trial that is
   already certainly outside its target). Sets `thermo N` (the criteria are read from the
   thermo step's computes) and the string variable eq_end: equilibrium, below or limit.
   Manual page: pair_styles/doc/tropdem_equilibrate.md.
------------------------------------------------------------------------- */
#ifndef TROPDEM_EQUILIBRATE_COMMAND_H
#define TROPDEM_EQUILIBRATE_COMMAND_H

#include "command.h"

#include <string>

namespace LAMMPS_NS {

class EquilibrateCommand : public Command {
 public:
  EquilibrateCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  double value(const std::string &name);
};

}    // namespace LAMMPS_NS

#endif
