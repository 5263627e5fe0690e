/* ----------------------------------------------------------------------
   tropdem — compute contact/local, see compute_contact_local.h
------------------------------------------------------------------------- */
#include "compute_contact_local.h"
#include "requirements.h"

#include "atom.h"
#include "error.h"
#include "fix_contact_memory.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "pair_granular_tropdem.h"
#include "update.h"

using namespace LAMMPS_NS;

static constexpr int NCOLS = 2 + PairGranularTropdem::NSINGLE;

ComputeContactLocal::ComputeContactLocal(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), nmax(0), rows(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal compute contact/local command: takes no arguments");
  tropdem::require_spheres(lmp, "compute contact/local", true);
  tropdem::require_pair(lmp, "compute contact/local");
  local_flag = 1;
  size_local_cols = NCOLS;
}

ComputeContactLocal::~ComputeContactLocal()
{
  memory->destroy(rows);
}

void ComputeContactLocal::init()
{
  pair = dynamic_cast<PairGranularTropdem *>(force->pair_match("granular/tropdem", 1, 0));
  if (!pair) error->all(FLERR, "Compute contact/local needs pair_style granular/tropdem");
}

int ComputeContactLocal::count_or_fill(bool fill)
{
  NeighList *list = pair->pair_list();
  FixContactMemory *cmem = pair->contact_memory();
  if (!list || !cmem || !cmem->slots_valid())
    error->one(FLERR, "Compute contact/local: no force evaluation of granular/tropdem yet (run 0)");
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type, *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  double fforce;
  int n = 0;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[i] & groupbit) || !(mask[j] & groupbit)) continue;
      if (j >= nlocal && tag[i] > tag[j]) continue;    // the other rank reports it
      const double dx = x[j][0] - x[i][0], dy = x[j][1] - x[i][1], dz = x[j][2] - x[i][2];
      const double lim = radius[i] + radius[j] + pair->range_of(type[i], type[j]);
      if (dx * dx + dy * dy + dz * dz >= lim * lim) continue;
      // into a buffer first: a pair within range need not interact (a coarse pair has no
      // attraction), so rows may hold no row for it (none at all when nothing interacts)
      double tmp[PairGranularTropdem::NSINGLE];
      if (!pair->contact_values(i, j, cmem->slot(i, jj), false, tmp, fforce)) continue;
      if (fill) {
        rows[n][0] = (double) tag[i];
        rows[n][1] = (double) tag[j];
        for (int k = 0; k < PairGranularTropdem::NSINGLE; k++) rows[n][2 + k] = tmp[k];
      }
      n++;
    }
  }
  return n;
}

void ComputeContactLocal::compute_local()
{
  invoked_local = update->ntimestep;
  const int n = count_or_fill(false);
  if (n > nmax) {
    nmax = n + n / 4 + 16;
    memory->destroy(rows);
    memory->create(rows, nmax, NCOLS, "contact/local:rows");
  }
  size_local_rows = count_or_fill(true);
  array_local = rows;
}

double ComputeContactLocal::memory_usage()
{
  return (double) nmax * NCOLS * sizeof(double);
}
