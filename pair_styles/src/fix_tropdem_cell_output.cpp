/* ----------------------------------------------------------------------
   tropdem — fix tropdem/cell: the global output vector (see fix_tropdem_cell.h,
   doc/fix_tropdem_cell.md)
------------------------------------------------------------------------- */
#include "fix_tropdem_cell.h"
#include "requirements.h"
#include "stress_state.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "input.h"
#include "memory.h"
#include "modify.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

void FixTropdemCell::fill_output()
{
  double len[3], sig[3], eps[3];
  for (int k = 0; k < 3; k++) {
    len[k] = length(k);
    sig[k] = (wforce[2 * k] + wforce[2 * k + 1]) / (2.0 * area(k));
    eps[k] = (ref[k] - len[k]) / ref[k];
  }
  const double vol = len[0] * len[1] * len[2];
  const double vref = ref[0] * ref[1] * ref[2];
  const double p = tropdem::mean_stress(sig);
  double rate = 0.0;
  for (int k = 0; k < 3; k++)
    rate = std::max(rate, std::fabs(vel[2 * k + 1] - vel[2 * k]) / len[k]);

  for (int k = 0; k < 3; k++) {
    out[OUT_WALL + 2 * k] = lo[k];
    out[OUT_WALL + 2 * k + 1] = hi[k];
    out[OUT_SIGMA + k] = sig[k];
    out[OUT_RATE + k] = vel[2 * k + 1] - vel[2 * k];
  }
  out[OUT_EA] = eps[2];
  out[OUT_EV] = (vref - vol) / vref;
  out[OUT_VOLUME] = vol;
  out[OUT_E] = vsolid > 0.0 ? vol / vsolid - 1.0 : 0.0;
  out[OUT_P] = p;
  out[OUT_Q] = tropdem::deviator_stress(sig);
  out[OUT_INUM] = tropdem::inertial_number(rate, d50, rho, p);
  out[OUT_EX] = eps[0];
  out[OUT_EY] = eps[1];
  double nc = 0.0;
  for (int w = 0; w < NWALL; w++) {
    out[OUT_WFORCE + w] = wforce[w];
    nc += wcount[w];
  }
  out[OUT_NCONTACT] = nc;
}

double FixTropdemCell::compute_vector(int n)
{
  return out[n];
}
