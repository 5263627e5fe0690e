/* ----------------------------------------------------------------------
   tropdem — fix TROPDEM/MEMORY, see fix_contact_memory.h
------------------------------------------------------------------------- */
#include "fix_contact_memory.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"
#include "utils.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixContactMemory::FixContactMemory(LAMMPS *lmp, int narg, char **arg) :
    FixPerAtomRecords(lmp, narg, arg, narg == 4 ? utils::inumeric(FLERR, arg[3], false, lmp) : 1),
    list(nullptr), nval(records.nvalue()), valid(false), synced_step(-1), range(0.0)
{
  if (narg != 4) error->all(FLERR, "Illegal fix {} command: expects one value count", style);
  if (nval <= 0) error->all(FLERR, "Illegal fix {} value count {}", style, nval);
  parity.assign(nval, 1.0);
  force_reneighbor = 1;
  next_reneighbor = -1;
  for (int k = 0; k < 3; k++) boxlo_hold[k] = boxhi_hold[k] = 0.0;
}

FixContactMemory::~FixContactMemory() = default;

int FixContactMemory::setmask()
{
  return PRE_EXCHANGE | POST_NEIGHBOR | POST_INTEGRATE | MIN_PRE_EXCHANGE | MIN_POST_NEIGHBOR
      | POST_RUN;
}

void FixContactMemory::init()
{
  if (range > 0.0 && neighbor->skin <= range)
    error->all(FLERR,
               "Neighbor skin {} must be larger than the pair's interaction range beyond "
               "contact D0 = {} (use e.g. 'neighbor {} multi')",
               neighbor->skin, range, 2.0 * range);
}

/* ----------------------------------------------------------------------
   slots <-> per-atom records
------------------------------------------------------------------------- */

void FixContactMemory::sync_records()
{
  if (!valid || synced_step == update->ntimestep) return;
  const int nlocal = atom->nlocal;
  tagint *tag = atom->tag;
  for (int i = 0; i < nlocal; i++) records.clear(i);

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const double *v = slot(i, jj);
      bool active = false;
      for (int m = 0; m < nval; m++)
        if (v[m] != 0.0) {
          active = true;
          break;
        }
      if (!active) continue;
      const int j = jlist[jj] & NEIGHMASK;
      std::memcpy(records.append(i, tag[j]), v, nval * sizeof(double));
      // with a newton-off list a ghost partner keeps its own copy on its own rank
      if (j < nlocal) {
        double *w = records.append(j, tag[i]);
        for (int m = 0; m < nval; m++) w[m] = parity[m] * v[m];
      }
    }
  }
  synced_step = update->ntimestep;
  update_exchange_size();
}

void FixContactMemory::records_to_slots()
{
  const int nlocal = atom->nlocal;
  tagint *tag = atom->tag;
  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  offset.assign(nlocal > 0 ? nlocal : 1, 0);
  size_t n = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    offset[i] = n;
    n += numneigh[i];
  }
  values.assign(n * nval, 0.0);

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (records.count(i) == 0) continue;
    const int *jlist = firstneigh[i];
    for (int jj = 0; jj < numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int k = records.find(i, tag[j]);
      if (k >= 0) std::memcpy(slot(i, jj), records.values(i, k), nval * sizeof(double));
    }
  }
  valid = true;
  synced_step = -1;
}

/* ---------------------------------------------------------------------- */

void FixContactMemory::pre_exchange()
{
  sync_records();
  valid = false;    // atoms are about to move
}

void FixContactMemory::post_run()
{
  // leave the per-atom records current for commands between runs (write_restart,
  // delete_atoms, ...); the slots stay valid for a following 'run N pre no'
  sync_records();
}

void FixContactMemory::setup_post_neighbor()
{
  post_neighbor();
}

void FixContactMemory::post_neighbor()
{
  records_to_slots();

  // reference positions for the range-beyond-contact rebuild trigger
  if (range > 0.0) {
    const int nlocal = atom->nlocal;
    double **x = atom->x;
    xhold.resize(3 * (size_t) (nlocal > 0 ? nlocal : 1));
    for (int i = 0; i < nlocal; i++)
      for (int k = 0; k < 3; k++) xhold[3 * i + k] = x[i][k];
    for (int k = 0; k < 3; k++) {
      boxlo_hold[k] = domain->boxlo[k];
      boxhi_hold[k] = domain->boxhi[k];
    }
  }
}

void FixContactMemory::post_integrate()
{
  if (range <= 0.0 || !valid) return;
  const int nlocal = atom->nlocal;
  double **x = atom->x;
  double maxsq = 0.0;
  for (int i = 0; i < nlocal; i++) {
    const double dx = x[i][0] - xhold[3 * i];
    const double dy = x[i][1] - xhold[3 * i + 1];
    const double dz = x[i][2] - xhold[3 * i + 2];
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (r2 > maxsq) maxsq = r2;
  }
  double boxdelta = 0.0;
  if (domain->box_change) {
    double lo = 0.0, hi = 0.0;
    for (int k = 0; k < 3; k++) {
      lo += (domain->boxlo[k] - boxlo_hold[k]) * (domain->boxlo[k] - boxlo_hold[k]);
      hi += (domain->boxhi[k] - boxhi_hold[k]) * (domain->boxhi[k] - boxhi_hold[k]);
    }
    boxdelta = sqrt(lo > hi ? lo : hi);
    if (domain->triclinic) boxdelta += fabs(domain->xy) + fabs(domain->xz) + fabs(domain->yz);
  }
  const double trigger = 0.5 * (neighbor->skin - range - boxdelta);
  int flag = (trigger <= 0.0 || maxsq > trigger * trigger) ? 1 : 0;
  int any;
  MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) next_reneighbor = update->ntimestep;
}

/* ----------------------------------------------------------------------
   single(): the pair (i, j) is stored in i's row, or in j's row when both are owned
------------------------------------------------------------------------- */

double *FixContactMemory::find_slot(int i, int j, bool &flip)
{
  flip = false;
  if (!valid) return nullptr;
  const int nlocal = atom->nlocal;
  for (int pass = 0; pass < 2; pass++) {
    const int a = pass ? j : i, b = pass ? i : j;
    if (a >= nlocal) continue;
    const int *jlist = list->firstneigh[a];
    const int jnum = list->numneigh[a];
    for (int jj = 0; jj < jnum; jj++)
      if ((jlist[jj] & NEIGHMASK) == b) {
        flip = pass == 1;
        return slot(a, jj);
      }
  }
  return nullptr;
}

double FixContactMemory::memory_usage()
{
  return FixPerAtomRecords::memory_usage() + (double) values.capacity() * sizeof(double)
      + (double) offset.capacity() * sizeof(size_t) + (double) xhold.capacity() * sizeof(double);
}
