/* -*- c++ -*- ----------------------------------------------------------
   tropdem — fix TROPDEM/MEMORY: per-contact history that survives neighbour-list rebuilds,
   atom sorting, migration between MPI ranks and restart files. Created by the pair style; it
   knows nothing of physics: it moves N doubles per contact, negating the ones the owner marks
   as odd under the exchange of the two particles when a record is copied to the partner.

   Two views of the same data (the scheme of LAMMPS' own fix NEIGH_HISTORY, written anew):
   - slots aligned with the owner's neighbour list (read and written by the pair every step);
   - per-atom partner records (PerAtomRecords) rebuilt from the slots before atoms move
     (pre_exchange, end of run, restart output), read back into slots after a rebuild.
   The pair works on a half list with newton off, so every pair with an owned atom is in that
   atom's list on its own rank: records never have to be sent to a ghost's owner.

   It also guarantees the pair's range beyond contact (attraction out to D0): a size list holds
   pairs with r < R_i + R_j + skin at the build, so it forces a rebuild as soon as two atoms
   could have closed that margin to less than the range (2 max displacement + box change
   > skin - range), which LAMMPS' own half-skin rule does not ensure.
------------------------------------------------------------------------- */
#ifdef FIX_CLASS
#else

#ifndef TROPDEM_FIX_CONTACT_MEMORY_H
#define TROPDEM_FIX_CONTACT_MEMORY_H

#include "fix_per_atom_records.h"

#include <vector>

namespace LAMMPS_NS {

class FixContactMemory : public FixPerAtomRecords {
 public:
  FixContactMemory(class LAMMPS *, int, char **);
  ~FixContactMemory() override;
  int setmask() override;
  void init() override;
  void setup_post_neighbor() override;
  void post_integrate() override;
  void pre_exchange() override;
  void post_neighbor() override;
  void min_pre_exchange() override { pre_exchange(); }
  void min_post_neighbor() override { post_neighbor(); }
  void post_run() override;

  double memory_usage() override;

  // used by the pair style
  void set_list(class NeighList *l) { list = l; }
  void set_parity(const std::vector<double> &p) { parity = p; }
  void set_range(double r) { range = r; }
  int nvalue() const { return records.nvalue(); }
  // history slot of neighbour jj of owned atom i (valid after post_neighbor)
  double *slot(int i, int jj) { return &values[(offset[i] + (size_t) jj) * nval]; }
  bool slots_valid() const { return valid; }
  // slot of the pair (i, j) for single(): sets flip if it is stored from j's side
  double *find_slot(int i, int j, bool &flip);
  // copy the slots to the per-atom records now (before output that reads them)
  void sync_records();

 private:
  class NeighList *list;
  int nval;
  std::vector<double> parity;    // +1 / -1 per value: sign of the partner's copy
  std::vector<double> values;    // slot values, nval per neighbour
  std::vector<size_t> offset;    // first slot of each owned atom
  bool valid;                    // slots aligned with the current list and atom order
  bigint synced_step;            // step of the last sync_records()

  // rebuild trigger for the range beyond contact
  double range;
  std::vector<double> xhold;
  double boxlo_hold[3], boxhi_hold[3];

  void records_to_slots();
  void records_changed() override { valid = false; }
  void before_output() override { sync_records(); }
};

}    // namespace LAMMPS_NS

#endif
#endif
