/* -*- c++ -*- ----------------------------------------------------------
   tropdem — one calibration search of the preparation as the deck runs it (plain C++, no
   LAMMPS types; tested in unittest/test_calibration.cpp): a RootSearch (root_search.h) plus
   what ends it in the deck —
   - inactive (its target not asked for): no search; done at once, the one trial X0 kept;
   - within the tolerance: done, the trial kept (the state the deck holds);
   - the bracket closed between neighbouring counts (stalled), or the trial limit reached after
     a result: done, the last trial kept, with a note (the deck's WARNING);
   - the limit reached after a trial that could not be run (fail): done, the closest trial to
     the target that ran is kept (the deck runs it again: its state is gone), with a note; none
     ran: unreachable;
   - the target out of reach of [min, max]: unreachable (the deck's ERROR).
   Used by the tropdem_search command (search_command.cpp).
------------------------------------------------------------------------- */
#ifndef TROPDEM_CALIBRATION_H
#define TROPDEM_CALIBRATION_H

#include "root_search.h"

#include <cmath>
#include <string>

namespace tropdem {

class Calibration {
 public:
  enum class Status { Trial, Done, Unreachable };
  enum class End { None, Reached, Inactive, Stalled, Limit };

  // max_trials 0: no limit; dfdx 0: no expected slope for the first step (root_search.h)
  Calibration(double target, double tol, double xmin, double xmax, int slope, bool integer,
              double x0, bool active, int max_trials, double dfdx = 0.0) :
      root_(target, tol, xmin, xmax, slope, integer), target_(target), max_trials_(max_trials)
  {
    root_.set_dfdx(dfdx);
    if (active) {
      root_.start(x0);
    } else {
      status_ = Status::Done;
      end_ = End::Inactive;
      kept_ = x0;
    }
  }

  // the trial at x gave f
  Status result(double x, double f)
  {
    const RootSearch::Status st = root_.result(x, f);
    if (!ran_ || std::fabs(f - target_) < std::fabs(best_f_ - target_)) {
      best_x_ = x;
      best_f_ = f;
    }
    ran_ = true;
    kept_f_ = f;
    if (st == RootSearch::Status::Done) return end(Status::Done, End::Reached, x);
    if (st == RootSearch::Status::Unreachable) return end(Status::Unreachable, End::None, x);
    if (st == RootSearch::Status::Stalled) return end(Status::Done, End::Stalled, x);
    if (limit_reached()) return end(Status::Done, End::Limit, x);
    return status_ = Status::Trial;
  }

  // x could not be tried (x and above are out of reach)
  Status fail(double x)
  {
    const RootSearch::Status st = root_.fail(x);
    if (st == RootSearch::Status::Unreachable) return end(Status::Unreachable, End::None, x);
    if (limit_reached()) {
      if (!ran_) return end(Status::Unreachable, End::Limit, x);
      kept_f_ = best_f_;
      return end(Status::Done, End::Limit, best_x_);
    }
    return status_ = Status::Trial;
  }

  Status status() const { return status_; }
  // Trial: the trial to run; Done: the trial kept
  double next() const { return status_ == Status::Trial ? root_.next() : kept_; }
  End end() const { return end_; }
  // the kept trial's value (Done after a trial ran)
  double kept_value() const { return kept_f_; }
  bool active() const { return end_ != End::Inactive; }
  int trials() const { return root_.trials(); }
  double x_max() const { return root_.x_max(); }
  double f_min() const { return root_.f_min(); }
  double f_max() const { return root_.f_max(); }

 private:
  bool limit_reached() const { return max_trials_ > 0 && root_.trials() >= max_trials_; }
  Status end(Status s, End e, double kept)
  {
    kept_ = kept;
    end_ = e;
    return status_ = s;
  }

  RootSearch root_;
  double target_;
  int max_trials_;
  Status status_ = Status::Trial;
  End end_ = End::None;
  double kept_ = 0;
  bool ran_ = false;
  double best_x_ = 0, best_f_ = 0, kept_f_ = 0;
};

}    // namespace tropdem

#endif
