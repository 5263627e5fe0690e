/* -*- c++ -*- ----------------------------------------------------------
   tropdem — base of the fixes that keep a PerAtomRecords list per owned atom (contact memory,
   contact registry): grows it with the atom arrays, moves it with sorting and migration and
   writes it into restart files. Derived fixes hook in where the records change under them
   (records_changed) or must be brought up to date before they are written (before_output).
------------------------------------------------------------------------- */
#ifndef TROPDEM_FIX_PER_ATOM_RECORDS_H
#define TROPDEM_FIX_PER_ATOM_RECORDS_H

#include "fix.h"
#include "per_atom_records.h"

namespace LAMMPS_NS {

class FixPerAtomRecords : public Fix {
 public:
  FixPerAtomRecords(class LAMMPS *, int, char **, int nvalue);
  ~FixPerAtomRecords() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  double memory_usage() override;

 protected:
  tropdem::PerAtomRecords records;
  virtual void records_changed() {}    // atoms were reordered or arrived
  virtual void before_output() {}      // records are about to be written
  void update_exchange_size();         // after records grew (Comm sizes its buffers from it)
  void note_size(int i)
  {
    if (records.packed_size(i) > maxexchange) maxexchange = records.packed_size(i);
  }
};

}    // namespace LAMMPS_NS

#endif
