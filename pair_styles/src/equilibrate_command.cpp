/* ----------------------------------------------------------------------
   tropdem — command tropdem_equilibrate, see equilibrate_command.h
------------------------------------------------------------------------- */
#include "equilibrate_command.h"

#include "comm.h"
#include "equilibrium.h"
#include "error.h"
#include "input.h"
#include "update.h"
#include "utils.h"
#include "variable.h"

#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;

namespace {

const char *USAGE = "expected 'tropdem_equilibrate every N max M ufr v_U TOL [contacts v_C] "
                    "[p v_P P PTOL]'";

}    // namespace

// the value of equal-style variable NAME as ${NAME} gives it (15 significant digits)
double EquilibrateCommand::value(const std::string &name)
{
  const char *text = input->variable->retrieve(name.c_str());
  if (!text) error->all(FLERR, "tropdem_equilibrate: variable {} does not exist", name);
  return std::atof(text);
}

void EquilibrateCommand::command(int narg, char **arg)
{
  // copies: the runs below reuse the input buffer the arguments point into
  const std::vector<std::string> a(arg, arg + narg);
  bigint every = 0;
  int max = 0;
  double ufr_tol = 0, p_target = 0, p_tol = 1;
  std::string ufr, contacts, p;
  // v_NAME: NAME
  auto variable = [&](const std::string &kw, const std::string &ref) {
    if (ref.compare(0, 2, "v_") != 0 || !utils::is_id(ref.substr(2)))
      error->all(FLERR, "tropdem_equilibrate: {} {}: expected an equal-style variable v_NAME",
                 kw, ref);
    return ref.substr(2);
  };
  for (size_t i = 0; i < a.size();) {
    const std::string &kw = a[i];
    auto need = [&](size_t n) {
      if (i + n >= a.size())
        error->all(FLERR, "tropdem_equilibrate: keyword {} needs {} value(s); {}", kw, n, USAGE);
    };
    if (kw == "every") {
      need(1);
      every = utils::bnumeric(FLERR, a[i + 1], false, lmp);
      if (every <= 0) error->all(FLERR, "tropdem_equilibrate: every {}: must be > 0", a[i + 1]);
      i += 2;
    } else if (kw == "max") {
      need(1);
      max = utils::inumeric(FLERR, a[i + 1], false, lmp);
      if (max <= 0) error->all(FLERR, "tropdem_equilibrate: max {}: must be > 0", a[i + 1]);
      i += 2;
    } else if (kw == "ufr") {
      need(2);
      ufr = variable(kw, a[i + 1]);
      ufr_tol = utils::numeric(FLERR, a[i + 2], false, lmp);
      if (ufr_tol <= 0) error->all(FLERR, "tropdem_equilibrate: ufr tolerance {}: must be > 0", a[i + 2]);
      i += 3;
    } else if (kw == "contacts") {
      need(1);
      contacts = variable(kw, a[i + 1]);
      i += 2;
    } else if (kw == "p") {
      need(3);
      p = variable(kw, a[i + 1]);
      p_target = utils::numeric(FLERR, a[i + 2], false, lmp);
      p_tol = utils::numeric(FLERR, a[i + 3], false, lmp);
      if (p_target <= 0) error->all(FLERR, "tropdem_equilibrate: p target {}: must be > 0", a[i + 2]);
      if (p_tol <= 0) error->all(FLERR, "tropdem_equilibrate: p tolerance {}: must be > 0", a[i + 3]);
      i += 4;
    } else {
      error->all(FLERR, "tropdem_equilibrate: unknown keyword {}; {}", kw, USAGE);
    }
  }
  if (every == 0) error->all(FLERR, "tropdem_equilibrate: keyword every is required; {}", USAGE);
  if (max == 0) error->all(FLERR, "tropdem_equilibrate: keyword max is required; {}", USAGE);
  if (ufr.empty()) error->all(FLERR, "tropdem_equilibrate: keyword ufr is required; {}", USAGE);
  // the variables are checked before the first chunk (an error now, not after it)
  const std::pair<const char *, const std::string *> refs[] = {{"ufr", &ufr}, {"contacts", &contacts}, {"p", &p}};
  for (const auto &ref : refs) {
    if (ref.second->empty()) continue;
    const int ivar = input->variable->find(ref.second->c_str());
    if (ivar < 0)
      error->all(FLERR, "tropdem_equilibrate: {} v_{}: variable {} does not exist", ref.first, *ref.second, *ref.second);
    if (!input->variable->equalstyle(ivar))
      error->all(FLERR, "tropdem_equilibrate: {} v_{}: variable {} is not equal-style", ref.first, *ref.second, *ref.second);
  }

  // thermo output on every chunk's last step: the variables read the computes it invoked
  input->one(fmt::format("thermo {}", every));
  bool reached = false;
  for (int chunk = 0; chunk < max && !reached; ++chunk) {
    input->one(fmt::format("run {}", every));
    const double c = contacts.empty() ? 1.0 : value(contacts);
    reached = tropdem::in_equilibrium(value(ufr), ufr_tol, c, p.empty() ? 0.0 : value(p),
                                      p_target, p_tol);
  }
  const double u = value(ufr);
  const std::string stress = p.empty() ? "" : fmt::format(" p {:.6g} Pa (target {})", value(p), p_target);
  const std::string count = contacts.empty() ? "" : fmt::format(" contacts {}", value(contacts));
  if (comm->me == 0) {
    if (!reached)
      error->warning(FLERR, "tropdem_equilibrate: no equilibrium after {} chunks of {} steps: "
                     "ufr {:.3g} (tolerance {}){}; raise max", max, every, u, ufr_tol, stress);
    utils::logmesg(lmp, "equilibrate: step {} ufr {:.3g}{}{}\n", update->ntimestep, u, stress, count);
  }
}
