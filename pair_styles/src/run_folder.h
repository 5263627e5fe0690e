/* -*- c++ -*- ----------------------------------------------------------
   tropdem — the files of a lab run folder (decks/README.md, "Run folders"): what
   `tropdem_deck run`, `runkey` and `finish` do to them. Plain C++ and POSIX, no LAMMPS (the
   GoogleTests in unittest/test_run_folder.cpp call it directly); the command runs it on rank 0.
------------------------------------------------------------------------- */
#ifndef TROPDEM_RUN_FOLDER_H
#define TROPDEM_RUN_FOLDER_H

#include <string>
#include <vector>

namespace tropdem {
namespace run_folder {

// a checkpoint of a run: DIR/ckpt.<step>.restart
struct Checkpoint {
  std::string file;    // empty: none
  long long step = -1;
};

// The newest complete checkpoint in DIR: the files ckpt.<digits>.restart in step order, where
// one smaller than 9/10 of the size of the last one taken (integer division) was cut short by a
// hard kill and is skipped. None (file empty) without a checkpoint or without DIR.
Checkpoint newest_checkpoint(const std::string &dir);

// FILE (thermo.txt) rewritten with its first line and every row once (the first one written),
// no other comment line ('#' first) and, if last >= 0, no row whose step (first word, as a
// number) is past last. A missing FILE is left missing. Returns false if it cannot be written.
bool clean_thermo(const std::string &file, long long last = -1);

// removes DIR/particles.<n>.dump and DIR/contacts.<n>.dump with n > step
void drop_frames_after(const std::string &dir, long long step);

// removes the outputs of an earlier run from DIR: thermo.txt, summary.json, log.lammps,
// legs.txt, run.key, ckpt.*.restart, particles.*.dump, contacts.*.dump, and the include files
// the decks of earlier versions wrote (resume.in, key.in, reference.in, reversal.in, hold.in,
// ramp.in, run.key.now)
void remove_outputs(const std::string &dir);

// The difference of two run keys ("name value" pairs, a line's odd last word ignored): for
// each pair of NOW in order, "name (none) -> value" if WAS lacks the name, "name old -> new" if
// its value differs (as text); then "name old -> (none)" for each name of WAS (in its order)
// that NOW lacks; joined by ", ". Empty if they hold the same pairs.
std::string key_difference(const std::string &was, const std::string &now);

// the contents of FILE ("" if it cannot be read); false in *ok then
std::string read_text(const std::string &file, bool *ok = nullptr);

// the names in DIR (no . and ..), sorted; empty if DIR cannot be read
std::vector<std::string> entries(const std::string &dir);

}    // namespace run_folder
}    // namespace tropdem

#endif
