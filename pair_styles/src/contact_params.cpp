/* ----------------------------------------------------------------------
   tropdem — parameter sets and their parsing, see contact_params.h
------------------------------------------------------------------------- */
#include "contact_params.h"

#include "error.h"
#include "utils.h"

#include <cstring>
#include <string>

using namespace LAMMPS_NS;

namespace tropdem {

ParamPair table2_defaults()
{
  ParamPair p;
  p.coarse.emod = 370e6;
  p.coarse.kratio = 1.0;
  p.coarse.mu = 0.4;
  p.coarse.mur = 0.7;
  p.fine.emod = 30e6;
  p.fine.kratio = 1.0;
  p.fine.mu = 0.4;
  p.fine.mur = 0.37;
  p.fine.f0 = 1.5;
  p.fine.d0 = 0.5e-3;
  return p;
}

namespace {

  struct Keyword {
    const char *name;
    double LawParams::*field;
    bool positive;    // strictly > 0 (else >= 0)
    bool fine_only;
  };

  const Keyword keywords[] = {
      {"emod", &LawParams::emod, true, false},   {"kratio", &LawParams::kratio, true, false},
      {"mu", &LawParams::mu, false, false},      {"mur", &LawParams::mur, false, false},
      {"betan", &LawParams::betan, false, false}, {"betas", &LawParams::betas, false, false},
      {"f0", &LawParams::f0, false, true},       {"d0", &LawParams::d0, false, true},
  };

}    // namespace

void parse_param_blocks(LAMMPS *lmp, const char *style, int narg, char **arg, ParamPair &p)
{
  Error *error = lmp->error;
  LawParams *set = nullptr;
  const char *setname = nullptr;
  for (int iarg = 0; iarg < narg;) {
    if (strcmp(arg[iarg], "coarse") == 0 || strcmp(arg[iarg], "fine") == 0) {
      set = (arg[iarg][0] == 'c') ? &p.coarse : &p.fine;
      setname = arg[iarg];
      iarg++;
      continue;
    }
    const Keyword *kw = nullptr;
    for (const auto &k : keywords)
      if (strcmp(arg[iarg], k.name) == 0) kw = &k;
    if (!kw)
      error->all(FLERR,
                 "pair_coeff {}: unknown keyword '{}' (expected coarse, fine, emod, kratio, mu, "
                 "mur, f0, d0, betan, betas)",
                 style, arg[iarg]);
    if (!set)
      error->all(FLERR, "pair_coeff {}: keyword '{}' must follow 'coarse' or 'fine'", style,
                 kw->name);
    if (kw->fine_only && set == &p.coarse)
      error->all(FLERR,
                 "pair_coeff {}: keyword '{}' belongs to the fine set (coarse contacts have no "
                 "attraction)",
                 style, kw->name);
    if (iarg + 1 >= narg)
      error->all(FLERR, "pair_coeff {}: missing value after '{} {}'", style, setname, kw->name);
    const char *val = arg[iarg + 1];
    if (!utils::is_double(val))
      error->all(FLERR, "pair_coeff {}: value '{}' of '{} {}' is not a number", style, val,
                 setname, kw->name);
    const double v = utils::numeric(FLERR, val, false, lmp);
    if (!std::isfinite(v) || v < 0.0 || (kw->positive && v == 0.0))
      error->all(FLERR, "pair_coeff {}: '{} {}' must be {} (got {})", style, setname, kw->name,
                 kw->positive ? "> 0" : ">= 0", val);
    set->*(kw->field) = v;
    iarg += 2;
  }
  if ((p.fine.f0 > 0.0) != (p.fine.d0 > 0.0))
    error->all(FLERR,
               "pair_coeff {}: fine 'f0' and 'd0' must both be > 0 (attraction) or both 0 "
               "(none); got f0 = {}, d0 = {}",
               style, p.fine.f0, p.fine.d0);
  for (const LawParams *s : {&p.coarse, &p.fine})
    if (s->betan >= 1.0 || s->betas >= 1.0)
      error->all(FLERR, "pair_coeff {}: damping ratios betan, betas must be < 1", style);
}

}    // namespace tropdem
