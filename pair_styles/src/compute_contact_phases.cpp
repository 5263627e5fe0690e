/* ----------------------------------------------------------------------
   tropdem — compute contact/phases, see compute_contact_phases.h
------------------------------------------------------------------------- */
#include "compute_contact_phases.h"

#include "error.h"
#include "fix_contact_registry.h"
#include "force.h"
#include "pair_granular_tropdem.h"
#include "update.h"

using namespace LAMMPS_NS;

static constexpr int NVEC = 5;

ComputeContactPhases::ComputeContactPhases(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal compute contact/phases command: takes no arguments");
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  vector = new double[NVEC];
  for (int k = 0; k < NVEC; k++) vector[k] = 0.0;
}

ComputeContactPhases::~ComputeContactPhases()
{
  delete[] vector;
}

void ComputeContactPhases::init()
{
  pair = dynamic_cast<PairGranularTropdem *>(force->pair_match("granular/tropdem", 1, 0));
  if (!pair) error->all(FLERR, "Compute contact/phases needs pair_style granular/tropdem");
}

void ComputeContactPhases::compute_vector()
{
  invoked_vector = update->ntimestep;
  bigint local[PairGranularTropdem::N_COUNTS], all[PairGranularTropdem::N_COUNTS];
  for (int k = 0; k < PairGranularTropdem::N_COUNTS; k++) local[k] = pair->counts()[k];
  MPI_Allreduce(local, all, PairGranularTropdem::N_COUNTS, MPI_LMP_BIGINT, MPI_SUM, world);
  for (int k = 0; k < PairGranularTropdem::N_COUNTS; k++) vector[k] = (double) all[k];
  FixContactRegistry *reg = pair->registry();
  vector[3] = (double) reg->size();
  vector[4] = reg->recording() ? 1.0 : 0.0;
}
