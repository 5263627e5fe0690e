/* ----------------------------------------------------------------------
   tropdem — compute tropdem/stress, see compute_tropdem_stress.h
------------------------------------------------------------------------- */
#include "compute_tropdem_stress.h"
#include "stress_state.h"

#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

namespace {

// a finite number of keyword `what`, with an error that names it
double number(LAMMPS *lmp, const char *val, const char *what)
{
  if (!utils::is_double(val))
    lmp->error->all(FLERR, "compute tropdem/stress: value '{}' of '{}' is not a number", val,
                    what);
  const double v = utils::numeric(FLERR, val, false, lmp);
  if (!std::isfinite(v))
    lmp->error->all(FLERR, "compute tropdem/stress: value '{}' of '{}' is not finite", val, what);
  return v;
}

}    // namespace

ComputeTropdemStress::ComputeTropdemStress(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pressure(nullptr), rate(0.0), d50(-1.0), rho(-1.0)
{
  if (narg != 10)
    error->all(FLERR, "Illegal compute tropdem/stress command: expected 'compute ID all "
                      "tropdem/stress PRESSURE-ID rate R d50 D rho RHO'");
  if (igroup != 0) error->all(FLERR, "Compute tropdem/stress must use group all");
  pressure_id = arg[3];
  bool seen[3] = {false, false, false};
  for (int iarg = 4; iarg < narg; iarg += 2) {
    const char *kw = arg[iarg], *val = arg[iarg + 1];
    int k;
    if (strcmp(kw, "rate") == 0) {
      k = 0;
      if (strncmp(val, "v_", 2) == 0 && val[2] != '\0')
        rate_var = val + 2;
      else
        rate = number(lmp, val, "rate");
    } else if (strcmp(kw, "d50") == 0) {
      k = 1;
      d50 = number(lmp, val, "d50");
      if (d50 <= 0.0) error->all(FLERR, "compute tropdem/stress: 'd50' must be > 0 (got {})", val);
    } else if (strcmp(kw, "rho") == 0) {
      k = 2;
      rho = number(lmp, val, "rho");
      if (rho <= 0.0) error->all(FLERR, "compute tropdem/stress: 'rho' must be > 0 (got {})", val);
    } else {
      error->all(FLERR, "compute tropdem/stress: unknown keyword '{}' (expected rate, d50, rho)",
                 kw);
    }
    if (seen[k]) error->all(FLERR, "compute tropdem/stress: keyword '{}' given twice", kw);
    seen[k] = true;
  }
  vector_flag = 1;
  size_vector = NVEC;
  extvector = 0;
  vector = new double[NVEC];
  for (int k = 0; k < NVEC; k++) vector[k] = 0.0;
}

ComputeTropdemStress::~ComputeTropdemStress()
{
  delete[] vector;
}

void ComputeTropdemStress::init()
{
  pressure = modify->get_compute_by_id(pressure_id);
  if (!pressure)
    error->all(FLERR, "compute tropdem/stress: no compute with ID '{}' (the pressure compute)",
               pressure_id);
  if (!pressure->pressflag || !pressure->vector_flag || pressure->size_vector < 3)
    error->all(FLERR,
               "compute tropdem/stress: compute '{}' is not a pressure compute (compute "
               "pressure NULL virial)",
               pressure_id);
  if (!rate_var.empty()) {
    const int ivar = input->variable->find(rate_var.c_str());
    if (ivar < 0)
      error->all(FLERR, "compute tropdem/stress: variable '{}' of 'rate' does not exist",
                 rate_var);
    if (!input->variable->equalstyle(ivar))
      error->all(FLERR, "compute tropdem/stress: variable '{}' of 'rate' is not equal-style",
                 rate_var);
  }
}

void ComputeTropdemStress::compute_vector()
{
  invoked_vector = update->ntimestep;
  // as a variable invokes a compute (LAMMPS' invoked_flag, cleared for each output): a fix
  // such as deform/pressure may have invoked it earlier in this step, before it changed the box
  if (!(pressure->invoked_flag & Compute::INVOKED_VECTOR)) {
    pressure->compute_vector();
    pressure->invoked_flag |= Compute::INVOKED_VECTOR;
  }
  double sig[3];
  for (int k = 0; k < 3; k++) sig[k] = pressure->vector[k];
  // found again at each use: a deck may redefine the variable after the set-up
  double r = rate;
  if (!rate_var.empty()) {
    const int ivar = input->variable->find(rate_var.c_str());
    if (ivar < 0)
      error->all(FLERR, "compute tropdem/stress: variable '{}' of 'rate' does not exist",
                 rate_var);
    r = input->variable->compute_equal(ivar);
  }
  const double p = tropdem::mean_stress(sig);
  for (int k = 0; k < 3; k++) vector[k] = sig[k];
  vector[3] = p;
  vector[4] = tropdem::deviator_stress(sig);
  vector[5] = tropdem::inertial_number(std::fabs(r), d50, rho, p);
}
