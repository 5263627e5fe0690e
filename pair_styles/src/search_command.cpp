/* ----------------------------------------------------------------------
   tropdem — command tropdem_search, see search_command.h
------------------------------------------------------------------------- */
#include "search_command.h"

#include "calibration.h"
#include "comm.h"
#include "error.h"
#include "input.h"
#include "utils.h"

#include <map>
#include <memory>
#include <string>
#include <utility>

using namespace LAMMPS_NS;
using tropdem::Calibration;

namespace {

// a search and its first trial as given (an inactive search's one trial, passed on verbatim)
struct Search {
  std::unique_ptr<Calibration> cal;
  std::string x0;
  double target = 0, tol = 0;
};

// one search per (LAMMPS instance, ID); the trials `clear` the instance, not the plugin
std::map<std::pair<const LAMMPS *, std::string>, Search> &searches()
{
  static std::map<std::pair<const LAMMPS *, std::string>, Search> all;
  return all;
}

const char *status_name(Calibration::Status s)
{
  if (s == Calibration::Status::Done) return "done";
  if (s == Calibration::Status::Unreachable) return "unreachable";
  return "trial";
}

}    // namespace

void SearchCommand::command(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "tropdem_search: expected 'tropdem_search ID start|result|fail ...'");
  const std::string id = arg[0];
  if (!utils::is_id(id)) error->all(FLERR, "tropdem_search: ID {} must be letters, digits and _", id);
  const std::string action = arg[1];
  auto key = std::make_pair(static_cast<const LAMMPS *>(lmp), id);
  Search *s = nullptr;
  const bool me0 = comm->me == 0;

  if (action == "start") {
    if (narg < 3) error->all(FLERR, "tropdem_search start: missing X0");
    const double x0 = utils::numeric(FLERR, arg[2], false, lmp);
    double target = 0, tol = -1, xmin = 0, xmax = -1;
    int slope = 0, max_trials = 0;
    double dfdx = 0.0;
    bool integer = false, have_target = false, have_min = false, active = true;
    for (int i = 3; i < narg; i += 2) {
      const std::string kw = arg[i];
      if (i + 1 >= narg) error->all(FLERR, "tropdem_search start: keyword {} needs a value", kw);
      if (kw == "target") {
        target = utils::numeric(FLERR, arg[i + 1], false, lmp);
        have_target = true;
      } else if (kw == "tol") {
        tol = utils::numeric(FLERR, arg[i + 1], false, lmp);
      } else if (kw == "min") {
        xmin = utils::numeric(FLERR, arg[i + 1], false, lmp);
        have_min = true;
      } else if (kw == "max") {
        xmax = utils::numeric(FLERR, arg[i + 1], false, lmp);
      } else if (kw == "slope") {
        const std::string v = arg[i + 1];
        if (v == "+1" || v == "1") slope = 1;
        else if (v == "-1") slope = -1;
        else error->all(FLERR, "tropdem_search start: slope {}: expected +1 or -1", v);
      } else if (kw == "integer") {
        integer = utils::logical(FLERR, arg[i + 1], false, lmp) == 1;
      } else if (kw == "trials") {
        max_trials = utils::inumeric(FLERR, arg[i + 1], false, lmp);
        if (max_trials <= 0) error->all(FLERR, "tropdem_search start: trials {}: must be > 0", arg[i + 1]);
      } else if (kw == "dfdx") {
        dfdx = utils::numeric(FLERR, arg[i + 1], false, lmp);
        if (dfdx == 0.0) error->all(FLERR, "tropdem_search start: dfdx {}: must not be 0", arg[i + 1]);
      } else if (kw == "active") {
        active = utils::logical(FLERR, arg[i + 1], false, lmp) == 1;
      } else {
        error->all(FLERR, "tropdem_search start: unknown keyword {}", kw);
      }
    }
    if (!have_target) error->all(FLERR, "tropdem_search start: keyword target is required");
    if (tol <= 0) error->all(FLERR, "tropdem_search start: keyword tol is required (> 0)");
    if (!have_min || xmax < 0) error->all(FLERR, "tropdem_search start: keywords min and max are required");
    if (xmax <= xmin) error->all(FLERR, "tropdem_search start: max {} must exceed min {}", xmax, xmin);
    if (slope == 0) error->all(FLERR, "tropdem_search start: keyword slope is required (+1: f rises with x, -1: it falls)");
    if (dfdx != 0.0 && (dfdx > 0) != (slope > 0))
      error->all(FLERR, "tropdem_search start: dfdx {} has the sign opposite to slope {}", dfdx, slope);
    // (an inactive search's one trial need not lie in the range it would search)
    if (active && (x0 < xmin || x0 > xmax))
      error->all(FLERR, "tropdem_search start: X0 {} outside [min, max] = [{}, {}]", x0, xmin, xmax);
    auto &slot = searches()[key];
    slot.cal = std::make_unique<Calibration>(target, tol, xmin, xmax, slope, integer, x0, active,
                                             max_trials, dfdx);
    slot.x0 = arg[2];
    slot.target = target;
    slot.tol = tol;
    s = &slot;
  } else if (action == "result" || action == "fail") {
    const int want = action == "result" ? 4 : 3;
    if (narg != want)
      error->all(FLERR, "tropdem_search {}: expected 'tropdem_search {} {}'", action, id,
                 action == "result" ? "result X F" : "fail X");
    auto it = searches().find(key);
    if (it == searches().end()) error->all(FLERR, "tropdem_search {}: no search {} started", action, id);
    s = &it->second;
    Calibration &c = *s->cal;
    if (c.status() != Calibration::Status::Trial)
      error->all(FLERR, "tropdem_search {}: search {} has ended ({})", action, id, status_name(c.status()));
    const double x = utils::numeric(FLERR, arg[2], false, lmp);
    if (action == "result") c.result(x, utils::numeric(FLERR, arg[3], false, lmp));
    else c.fail(x);
    const auto end = c.end();
    if (end == Calibration::End::Stalled && me0)
      error->warning(FLERR, "tropdem_search {}: the bracket closed between neighbouring counts "
                     "without a value within {} of {}; keeping the last trial {:.10g} (value {:.6g})",
                     id, s->tol, s->target, c.next(), c.kept_value());
    if (end == Calibration::End::Limit && c.status() == Calibration::Status::Done && me0)
      error->warning(FLERR, "tropdem_search {}: {} trials without a value within {} of {}; "
                     "keeping trial {:.10g} (value {:.6g}); raise its limit (trials {})", id,
                     c.trials(), s->tol, s->target, c.next(), c.kept_value(), c.trials());
    if (end == Calibration::End::Limit && c.status() == Calibration::Status::Unreachable)
      error->all(FLERR, "tropdem_search {}: none of its {} trials could be run (the last: {:.10g}); "
                 "raise its limit (trials {})", id, c.trials(), x, c.trials());
  } else {
    error->all(FLERR, "tropdem_search: unknown action {} (expected start, result or fail)", action);
  }

  const Calibration &c = *s->cal;
  const std::string next = c.active() ? fmt::format("{:.10g}", c.next()) : s->x0;
  input->one(fmt::format("variable {}_next string {}", id, next));
  input->one(fmt::format("variable {}_status string {}", id, status_name(c.status())));
  input->one(fmt::format("variable {}_trials string {}", id, c.trials()));
  input->one(fmt::format("variable {}_xmax string {:.10g}", id, c.x_max()));
  if (c.trials() > 0) {
    const bool any = c.f_min() <= c.f_max();    // (only fails so far: no value met)
    input->one(fmt::format("variable {}_fmin string {}", id, any ? fmt::format("{:.6g}", c.f_min()) : "none"));
    input->one(fmt::format("variable {}_fmax string {}", id, any ? fmt::format("{:.6g}", c.f_max()) : "none"));
  }
}
