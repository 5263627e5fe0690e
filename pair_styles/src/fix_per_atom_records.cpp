/* ----------------------------------------------------------------------
   tropdem — FixPerAtomRecords, see fix_per_atom_records.h
------------------------------------------------------------------------- */
#include "fix_per_atom_records.h"

#include "atom.h"

using namespace LAMMPS_NS;

FixPerAtomRecords::FixPerAtomRecords(LAMMPS *lmp, int narg, char **arg, int nvalue) :
    Fix(lmp, narg, arg), records(nvalue)
{
  restart_peratom = 1;
  create_attribute = 1;
  maxexchange_dynamic = 1;
  maxexchange = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
}

FixPerAtomRecords::~FixPerAtomRecords()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
}

void FixPerAtomRecords::update_exchange_size()
{
  maxexchange = records.max_packed_size(atom->nlocal);
}

void FixPerAtomRecords::grow_arrays(int nmax)
{
  records.grow(nmax);
}

void FixPerAtomRecords::copy_arrays(int i, int j, int /*delflag*/)
{
  records.copy(i, j);
  records_changed();
}

void FixPerAtomRecords::set_arrays(int i)
{
  records.clear(i);
}

int FixPerAtomRecords::pack_exchange(int i, double *buf)
{
  return records.pack(i, buf);
}

int FixPerAtomRecords::unpack_exchange(int nlocal, double *buf)
{
  const int n = records.unpack(nlocal, buf);
  if (n > maxexchange) maxexchange = n;
  records_changed();
  return n;
}

int FixPerAtomRecords::pack_restart(int i, double *buf)
{
  before_output();
  return records.pack(i, buf);
}

void FixPerAtomRecords::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[nlocal][m]);
  const int n = records.unpack(nlocal, &extra[nlocal][m]);
  if (n > maxexchange) maxexchange = n;
  records_changed();
}

int FixPerAtomRecords::size_restart(int i)
{
  before_output();
  return records.packed_size(i);
}

int FixPerAtomRecords::maxsize_restart()
{
  // rank 0 writes this value into the file: it must be the largest over all ranks
  before_output();
  int mine = records.max_packed_size(atom->nlocal), all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_MAX, world);
  return all;
}

double FixPerAtomRecords::memory_usage()
{
  return records.memory_usage();
}
