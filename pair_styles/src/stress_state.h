/* -*- c++ -*- ----------------------------------------------------------
   tropdem — the state of a loading cell from its principal stresses (compression positive,
   z axial): mean stress p' = (s_xx + s_yy + s_zz)/3, deviator q = s_zz - (s_xx + s_yy)/2 and
   the inertial number I = rate d50 sqrt(rho/p') (docs/model.md §7, §8). One implementation
   for both cells: fix tropdem/cell (wall stresses) and compute tropdem/stress (a pressure
   compute's tensor, the periodic cell).
------------------------------------------------------------------------- */
#ifndef TROPDEM_STRESS_STATE_H
#define TROPDEM_STRESS_STATE_H

#include <cmath>

namespace tropdem {

inline double mean_stress(const double s[3])
{
  return (s[0] + s[1] + s[2]) / 3.0;
}

inline double deviator_stress(const double s[3])
{
  return s[2] - 0.5 * (s[0] + s[1]);
}

// 0 when p' <= 0 or rho <= 0 (no confinement: I is undefined)
inline double inertial_number(double rate, double d50, double rho, double p)
{
  return (p > 0.0 && rho > 0.0) ? rate * d50 * std::sqrt(rho / p) : 0.0;
}

}    // namespace tropdem

#endif
