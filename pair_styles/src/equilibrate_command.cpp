/* ----------------------------------------------------------------------
   tropdem — command tropdem_equilibrate, see equilibrate_command.h
------------------------------------------------------------------------- */
#include "equilibrate_command.h"

#include "comm.h"
#include "error.h"
#include "input.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

// a value as the decks compared it: an equal-style variable substituted as text (%.15g)
double as_substituted(double v)
{
  return std::atof(fmt::format("{:.15g}", v).c_str());
}

}    // namespace

// the value of equal-style variable NAME as ${NAME} gives it (15 significant digits)
double EquilibrateCommand::value(const std::string &name)
{
  char *text = input->variable->retrieve(name.c_str());
  if (!text) error->all(FLERR, "tropdem_equilibrate: variable {} is not defined", name);
  return std::atof(text);
}

void EquilibrateCommand::command(int narg, char **arg)
{
  // copies: the runs below reuse the input buffer the arguments point into
  const std::vector<std::string> a(arg, arg + narg);
  const char *usage = "expected 'tropdem_equilibrate every N max M ufr TOL p P PTOL [below NAME X]'";
  bigint every = 0;
  int max = 0;
  double ufr_tol = -1, p_target = -1, p_tol = -1, below_x = 0;
  std::string below;
  for (size_t i = 0; i < a.size();) {
    const std::string &kw = a[i];
    auto need = [&](size_t n) {
      if (i + n >= a.size()) error->all(FLERR, "tropdem_equilibrate: keyword {} needs {} value(s); {}", kw, n, usage);
    };
    if (kw == "every") {
      need(1);
      every = utils::bnumeric(FLERR, a[i + 1], false, lmp);
      if (every <= 0) error->all(FLERR, "tropdem_equilibrate: every {} must be > 0", a[i + 1]);
      i += 2;
    } else if (kw == "max") {
      need(1);
      max = utils::inumeric(FLERR, a[i + 1], false, lmp);
      if (max <= 0) error->all(FLERR, "tropdem_equilibrate: max {} must be > 0", a[i + 1]);
      i += 2;
    } else if (kw == "ufr") {
      need(1);
      ufr_tol = utils::numeric(FLERR, a[i + 1], false, lmp);
      if (ufr_tol <= 0) error->all(FLERR, "tropdem_equilibrate: ufr {} must be > 0", a[i + 1]);
      i += 2;
    } else if (kw == "p") {
      need(2);
      p_target = utils::numeric(FLERR, a[i + 1], false, lmp);
      p_tol = utils::numeric(FLERR, a[i + 2], false, lmp);
      if (p_target < 0) error->all(FLERR, "tropdem_equilibrate: p {} must be >= 0 (0: no stress condition)", a[i + 1]);
      if (p_tol <= 0) error->all(FLERR, "tropdem_equilibrate: p tolerance {} must be > 0", a[i + 2]);
      i += 3;
    } else if (kw == "below") {
      need(2);
      below = a[i + 1];
      if (!utils::is_id(below)) error->all(FLERR, "tropdem_equilibrate: below {}: expected a variable name", below);
      below_x = utils::numeric(FLERR, a[i + 2], false, lmp);
      i += 3;
    } else {
      error->all(FLERR, "tropdem_equilibrate: unknown keyword {}; {}", kw, usage);
    }
  }
  if (every == 0) error->all(FLERR, "tropdem_equilibrate: keyword every is required; {}", usage);
  if (max == 0) error->all(FLERR, "tropdem_equilibrate: keyword max is required; {}", usage);
  if (ufr_tol < 0) error->all(FLERR, "tropdem_equilibrate: keyword ufr is required; {}", usage);
  if (p_target < 0) error->all(FLERR, "tropdem_equilibrate: keyword p is required; {}", usage);

  // thermo output every chunk: the variables below read computes the thermo step invoked
  input->one(fmt::format("thermo {}", every));
  std::string end = "limit";
  for (int chunk = 0; chunk < max; ++chunk) {
    input->one(fmt::format("run {}", every));
    const double ufr = value("ufr");
    const double contacts = value("ncontact");
    double perr = 0;
    if (p_target > 0) perr = as_substituted(std::fabs(value("p") - p_target) / p_target);
    if ((ufr < ufr_tol || contacts == 0) && perr < p_tol) {
      end = "equilibrium";
      break;
    }
    if (!below.empty() && value(below) < below_x) {
      end = "below";
      break;
    }
  }
  const double p = input->variable->compute_equal("v_p");
  const double ufr = input->variable->compute_equal("v_ufr");
  if (end == "limit" && comm->me == 0)
    error->warning(FLERR, "tropdem_equilibrate: no equilibrium after {} chunks of {} steps: ufr {:.3g} "
                   "(tolerance {}), p {:.6g} Pa (target {}); raise max (relax_max, comp_max)",
                   max, every, ufr, ufr_tol, p, p_target);
  if (comm->me == 0) {
    utils::logmesg(lmp, "equilibrate: step {} ufr {:.3g} p {:.6g} Pa (target {}) contacts {}{}\n",
                   update->ntimestep, ufr, p, p_target, value("ncontact"),
                   end == "below" ? fmt::format(" (stopped: {} below {})", below, below_x) : "");
  }
  input->one("variable eq_end string " + end);
}
