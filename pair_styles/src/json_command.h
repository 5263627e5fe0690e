/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_json: write a flat JSON object from key/value pairs,
     tropdem_json FILE key value [key value ...]
   values that parse as numbers are written as numbers, others as strings (the decks'
   sample and run summaries; LAMMPS' print cannot substitute variables inside quotes).
   Provenance keys follow: tropdem_commit (environment TROPDEM_COMMIT, set by the tropdem
   launcher to the deck's git commit; "unknown" without it), lammps_version, mpi_ranks, host,
   written_utc.
------------------------------------------------------------------------- */
#ifndef TROPDEM_JSON_COMMAND_H
#define TROPDEM_JSON_COMMAND_H

#include "command.h"

namespace LAMMPS_NS {

class JsonCommand : public Command {
 public:
  JsonCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;
};

}    // namespace LAMMPS_NS

#endif
