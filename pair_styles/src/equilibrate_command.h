/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_equilibrate: run in chunks until the packing is in equilibrium,
     tropdem_equilibrate every N max M ufr v_U TOL [contacts v_C] [p v_P P PTOL]
   runs `run N` at most M times and stops after the first chunk that ends in equilibrium
   (equilibrium.h: the unbalanced-force ratio v_U below TOL, or no contact left (v_C 0), and
   with p the mean stress v_P within PTOL x P of P > 0). Sets `thermo N` (the variables read
   computes the thermo output invoked on the chunk's last step). A WARNING if M chunks did not
   reach it. Manual page: pair_styles/doc/tropdem_equilibrate.md.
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
