/* ----------------------------------------------------------------------
   tropdem — command tropdem_search, see search_command.h
------------------------------------------------------------------------- */
#include "search_command.h"

#include "comm.h"
#include "error.h"
#include "input.h"
#include "root_search.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

using namespace LAMMPS_NS;
using tropdem::RootSearch;

namespace {

// a search and what the command adds to it: inactive (one trial at X0, no search), the most
// results it takes, and whether it has ended (done: within tol, or kept the last trial)
struct Search {
  std::unique_ptr<RootSearch> root;
  bool active = true;
  int max_trials = 0;    // 0: no limit
  bool ended = false;
  std::string status = "trial";
  double kept = 0;    // once ended: the trial kept
};

// one search per (LAMMPS instance, ID); the trials `clear` the instance, not the plugin
std::map<std::pair<const LAMMPS *, std::string>, Search> &searches()
{
  static std::map<std::pair<const LAMMPS *, std::string>, Search> all;
  return all;
}

const char *status_name(RootSearch::Status s)
{
  switch (s) {
    case RootSearch::Status::Trial: return "trial";
    case RootSearch::Status::Done: return "done";
    case RootSearch::Status::Unreachable: return "unreachable";
    case RootSearch::Status::Stalled: return "stalled";
  }
  return "trial";
}

// the command's status after a result or fail: a search that stalls (the bracket closed) or
// runs out of trials keeps its last trial, with a WARNING, and is done
void settle(LAMMPS *lmp, Search &s, RootSearch::Status st, const std::string &id, double x, double f)
{
  s.status = status_name(st);
  if (st == RootSearch::Status::Trial && s.max_trials > 0 && s.root->trials() >= s.max_trials) {
    if (lmp->comm->me == 0)
      lmp->error->warning(FLERR, "tropdem_search {}: {} trials without a value within the tolerance of "
                     "the target; keeping the last trial {} (value {}); raise its trials limit",
                     id, s.root->trials(), x, f);
    s.status = std::isnan(f) ? "unreachable" : "done";    // after a fail: nothing tried in reach
  } else if (st == RootSearch::Status::Stalled) {
    if (lmp->comm->me == 0)
      lmp->error->warning(FLERR, "tropdem_search {}: the bracket closed without a value within the "
                     "tolerance of the target; keeping the last trial {} (value {})", id, x, f);
    s.status = "done";
  }
  if (s.status == "done") s.kept = x;
  s.ended = s.status != "trial";
}

}    // namespace

void SearchCommand::command(int narg, char **arg)
{
  if (narg < 2) error->all(FLERR, "tropdem_search: expected 'tropdem_search ID start ...' or 'tropdem_search ID result X F'");
  const std::string id = arg[0];
  if (!utils::is_id(id)) error->all(FLERR, "tropdem_search: ID {} must be letters, digits and _", id);
  const std::string action = arg[1];
  auto key = std::make_pair(static_cast<const LAMMPS *>(lmp), id);
  Search *s = nullptr;

  if (action == "start") {
    if (narg < 3) error->all(FLERR, "tropdem_search start: missing X0");
    const double x0 = utils::numeric(FLERR, arg[2], false, lmp);
    double target = 0, tol = -1, xmin = 0, xmax = -1;
    int slope = 0, max_trials = 0;
    bool integer = false, have_target = false, have_min = false, active = true;
    for (int i = 3; i < narg; i += 2) {
      const std::string kw = arg[i];
      if (i + 1 >= narg) error->all(FLERR, "tropdem_search start: keyword {} needs a value", kw);
      if (kw == "target") {
        target = utils::numeric(FLERR, arg[i + 1], false, lmp);
        have_target = true;
      } else if (kw == "tol") {
        tol = utils::numeric(FLERR, arg[i + 1], false, lmp);
        if (tol <= 0) error->all(FLERR, "tropdem_search start: tol {} must be > 0", arg[i + 1]);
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
      } else if (kw == "active") {
        active = utils::logical(FLERR, arg[i + 1], false, lmp) == 1;
      } else if (kw == "trials") {
        max_trials = utils::inumeric(FLERR, arg[i + 1], false, lmp);
        if (max_trials <= 0) error->all(FLERR, "tropdem_search start: trials {} must be > 0", arg[i + 1]);
      } else {
        error->all(FLERR, "tropdem_search start: unknown keyword {}", kw);
      }
    }
    if (!have_target) error->all(FLERR, "tropdem_search start: keyword target is required");
    if (!active && (x0 < xmin || x0 > xmax)) {
      // no search: the one trial at X0 (its range is the search's, checked only when active)
      xmin = std::min(xmin, x0);
      xmax = std::max(xmax, x0);
    }
    if (tol <= 0) error->all(FLERR, "tropdem_search start: keyword tol is required");
    if (!have_min || xmax < 0) error->all(FLERR, "tropdem_search start: keywords min and max are required");
    if (xmax <= xmin) error->all(FLERR, "tropdem_search start: max {} must exceed min {}", xmax, xmin);
    if (slope == 0) error->all(FLERR, "tropdem_search start: keyword slope is required (+1: f rises with x, -1: it falls)");
    if (x0 < xmin || x0 > xmax) error->all(FLERR, "tropdem_search start: X0 {} outside [min, max] = [{}, {}]", x0, xmin, xmax);
    auto &slot = searches()[key];
    slot = Search();
    slot.root = std::make_unique<RootSearch>(target, tol, xmin, xmax, slope, integer);
    slot.root->start(x0);
    slot.active = active;
    slot.max_trials = max_trials;
    if (!active) {
      slot.ended = true;
      slot.status = "done";
      slot.kept = slot.root->next();
    }
    s = &slot;
  } else if (action == "result") {
    if (narg != 4) error->all(FLERR, "tropdem_search result: expected 'tropdem_search {} result X F'", id);
    auto it = searches().find(key);
    if (it == searches().end()) error->all(FLERR, "tropdem_search result: no search {} started", id);
    s = &it->second;
    if (s->ended) error->all(FLERR, "tropdem_search result: search {} has ended ({})", id, s->status);
    const double x = utils::numeric(FLERR, arg[2], false, lmp);
    const double f = utils::numeric(FLERR, arg[3], false, lmp);
    settle(lmp, *s, s->root->result(x, f), id, x, f);
  } else if (action == "fail") {
    if (narg != 3) error->all(FLERR, "tropdem_search fail: expected 'tropdem_search {} fail X'", id);
    auto it = searches().find(key);
    if (it == searches().end()) error->all(FLERR, "tropdem_search fail: no search {} started", id);
    s = &it->second;
    if (s->ended) error->all(FLERR, "tropdem_search fail: search {} has ended ({})", id, s->status);
    const double x = utils::numeric(FLERR, arg[2], false, lmp);
    settle(lmp, *s, s->root->fail(x), id, x, std::nan(""));
  } else {
    error->all(FLERR, "tropdem_search: unknown action {} (expected start, result or fail)", action);
  }

  const RootSearch &r = *s->root;
  input->one(fmt::format("variable {}_next string {:.10g}", id, s->status == "done" ? s->kept : r.next()));
  input->one(fmt::format("variable {}_status string {}", id, s->status));
  input->one(fmt::format("variable {}_trials string {}", id, r.trials()));
  input->one(fmt::format("variable {}_xmax string {:.10g}", id, r.x_max()));
  if (r.trials() > 0) {
    input->one(fmt::format("variable {}_fmin string {:.6g}", id, r.f_min()));
    input->one(fmt::format("variable {}_fmax string {:.6g}", id, r.f_max()));
  }
}
