/* -*- c++ -*- ----------------------------------------------------------
   tropdem — command tropdem_deck: services of the lab decks (decks/) that LAMMPS' input
   language lacks.
     tropdem_deck options FILE [FILE ...]
         every variable defined so far must be declared 'variable NAME index DEFAULT' in one
         of the FILEs (the decks' defaults and presets); an unknown name stops the run with an
         ERROR naming the closest known one, and a value that is not a number where the
         default is one stops it too. Called first thing by a deck, when the only variables
         are the -var options of the command line (and the deck's own defaults). Then the
         options not given are defined: the lines of the FILE preset_<preset>.in first,
         then those of the FILEs that are not presets
     tropdem_deck key VAR FILE name value [name value ...]
         VAR = 16 hex digits identifying the name/value list (numbers compared as numbers,
         so 1e5 and 100e3 are the same; a name written @name hashes the contents of the file
         its value names); FILE (unless 'none') receives the list, one 'name value' a line
     tropdem_deck lock BASE
         rank 0 creates the lock folder BASE.lock (with the process id and host), waiting
         while another live process holds it; a lock whose process is gone (same host) is
         taken over. The decks hold it while they prepare the sample BASE.restart
     tropdem_deck unlock BASE
         removes BASE.lock if this process holds it (a process that ends holding it, by an
         ERROR or quit, removes it and the unfinished BASE_prep/ folder at exit)
     tropdem_deck check TEST
         every option of the table OPTIONS (deck_command.cpp, the one source of the decks'
         option ranges) that applies to TEST (prepare drained undrained cyclic oedometer) is
         checked against its range and the relations between options; a value out of range
         stops every rank with 'ERROR: -var NAME VALUE: ...' and exit status 2
     tropdem_deck ranges FILE
         writes that table (markdown) to FILE (decks/README.md holds it)
     tropdem_deck claim DIR new|resume OVERWRITE
         claims the run folder DIR for this process (create-exclusive mkdir and an flock on
         DIR/.claim held until the process ends): a folder in use by another run, or holding
         an earlier run (new, OVERWRITE no), stops with an ERROR (status 2); resume on a
         finished run (DIR/summary.json) says so and exits 0; resume without DIR stops
     tropdem_deck state E P P0
         the state of a prepared sample: e <= 0 or |P/P0 - 1| > 0.5 stops with an ERROR
     tropdem_deck run DIR yes|no OVERWRITE SAMPLE PREPARE|none
         the start of a lab run in DIR (run_folder.h does the file work, rank 0): claim; a
         fresh run (no) makes a missing SAMPLE by the input file PREPARE and removes an
         earlier run's outputs; a resume (yes) picks the newest complete checkpoint (ckpt,
         ckpt_step) and removes the rows and frames after it; rundir = DIR, log in DIR
     tropdem_deck runkey DIR yes|no name value ...
         the options that make the test: written to DIR/run.key (no), or compared with it
         (yes: a difference stops with an ERROR naming what changed)
     tropdem_deck finish DIR
         DIR/thermo.txt with its first header line and every row once
------------------------------------------------------------------------- */
#ifndef TROPDEM_DECK_COMMAND_H
#define TROPDEM_DECK_COMMAND_H

#include "command.h"

#include <string>

namespace LAMMPS_NS {

class DeckCommand : public Command {
 public:
  DeckCommand(class LAMMPS *lmp) : Command(lmp) {}
  void command(int, char **) override;

 private:
  void options(int, char **);
  void key(int, char **);
  void lock(const std::string &);
  void unlock(const std::string &);
  void check(const std::string &);
  void ranges(const std::string &);
  void claim(const std::string &, const std::string &, const std::string &);
  void state(const std::string &, const std::string &, const std::string &);
  void run(const std::string &, const std::string &, const std::string &, const std::string &,
           const std::string &);
  void runkey(int, char **);
  void finish(const std::string &);
  [[noreturn]] void stop(int, const std::string &);
};

}    // namespace LAMMPS_NS

#endif
