/* -*- c++ -*- ----------------------------------------------------------
   tropdem — the equilibrium rule of the preparation (relaxation, compaction, hold), plain C++
   (no LAMMPS types; tested in unittest/test_equilibrium.cpp). After each chunk of steps the
   packing is in equilibrium when the unbalanced-force ratio is below its tolerance (or no
   contact is left: the ratio is then undefined) and, with a stress target P > 0, the mean
   stress p is within PTOL of it: |p - P| / P < PTOL. The values are those LAMMPS substitutes
   for ${name} of an equal-style variable, 15 significant digits (the decks compared them so
   before the rule moved into tropdem_equilibrate), and so is the relative stress error.
------------------------------------------------------------------------- */
#ifndef TROPDEM_EQUILIBRIUM_H
#define TROPDEM_EQUILIBRIUM_H

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tropdem {

// v as `${name}` gives an equal-style variable of value v: printed with %.15g, read back
inline double as_substituted(double v)
{
  char text[40];
  std::snprintf(text, sizeof text, "%.15g", v);
  return std::atof(text);
}

// the relative error |p - P| / P of the mean stress (0 without a stress target, P = 0)
inline double stress_error(double p, double p_target)
{
  return p_target > 0 ? as_substituted(std::fabs(p - p_target) / p_target) : 0.0;
}

// the rule after a chunk: ufr, contacts (the number of contacts) and p as substituted
inline bool in_equilibrium(double ufr, double ufr_tol, double contacts, double p,
                           double p_target, double p_tol)
{
  return (ufr < ufr_tol || contacts == 0) && stress_error(p, p_target) < p_tol;
}

}    // namespace tropdem

#endif
