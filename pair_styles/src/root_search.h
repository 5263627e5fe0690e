/* -*- c++ -*- ----------------------------------------------------------
   tropdem — the preparation's calibration searches as plain C++ (no LAMMPS types): find x
   with f(x) within tol of a target, for an f known only through trials (one compaction each)
   and monotone in x: e(mu_comp) increases, the fine share decreases with the number of
   overlapping pairs. Each trial costs minutes, so the search spends as few as it can:
   - before a bracket exists it steps outward (x doubled up to max, or towards min), by the
     secant through the last two trials where they lie on the same side, bounded to a factor 2;
     after the first trial, given an expected slope df/dx (dfdx: a measured typical value), by
     the Newton step with it, bounded the same way (one trial saved where f is near linear);
   - once f(lo) < target < f(hi), regula falsi with the Illinois modification (the endpoint
     kept twice in a row has its residual halved), so that neither end sticks as in plain
     regula falsi and convergence is superlinear on smooth f; integer x keeps strictly inside.
   Used by the tropdem_search command (search_command.cpp); tested in unittest/test_search.cpp.
------------------------------------------------------------------------- */
#ifndef TROPDEM_ROOT_SEARCH_H
#define TROPDEM_ROOT_SEARCH_H

#include <algorithm>
#include <cmath>
#include <limits>

namespace tropdem {

class RootSearch {
 public:
  enum class Status { Trial, Done, Unreachable, Stalled };

  // slope +1: f increases with x; -1: it decreases. integer: x is a count (trials rounded).
  RootSearch(double target, double tol, double xmin, double xmax, int slope, bool integer) :
      target_(target), tol_(tol), xmin_(xmin), xmax_(xmax), slope_(slope >= 0 ? 1 : -1),
      integer_(integer)
  {
  }

  // an expected df/dx for the first step (0: none; its sign must be the slope's)
  void set_dfdx(double dfdx) { dfdx_ = dfdx; }

  // the first trial
  double start(double x0)
  {
    next_ = snap(std::min(std::max(x0, xmin_), xmax_));
    status_ = Status::Trial;
    return next_;
  }

  // the trial at x gave f; returns the new status (next() is the next trial while Trial)
  Status result(double x, double f)
  {
    ++trials_;
    fseen_lo_ = std::min(fseen_lo_, f);
    fseen_hi_ = std::max(fseen_hi_, f);
    if (std::fabs(f - target_) < tol_) {
      next_ = x;
      return status_ = Status::Done;
    }
    const double g = slope_ * (f - target_);    // increasing in x, 0 at the target
    if (g < 0) {
      if (has_lo_ && has_hi_ && side_ == -1) ghi_ *= 0.5;    // Illinois
      lo_ = x;
      glo_ = g;
      has_lo_ = true;
      side_ = -1;
    } else {
      if (has_lo_ && has_hi_ && side_ == 1) glo_ *= 0.5;
      hi_ = x;
      ghi_ = g;
      has_hi_ = true;
      side_ = 1;
    }
    const bool same_side = has_prev_ && ((gprev_ < 0) == (g < 0)) && gprev_ != g && xprev_ != x;
    const bool first = !has_prev_;
    double secant = same_side ? x - g * (x - xprev_) / (g - gprev_) : 0.0;
    bool have_step = same_side;
    if (first && dfdx_ != 0.0) {    // the Newton step with the expected slope
      secant = x - (f - target_) / dfdx_;
      have_step = true;
    }
    has_prev_ = true;
    xprev_ = x;
    gprev_ = g;

    if (has_lo_ && has_hi_) {
      if (integer_ && hi_ - lo_ <= 1.0) return status_ = Status::Stalled;
      if (!integer_ && std::fabs(hi_ - lo_) <= 1e-9 * std::max(std::fabs(hi_), std::fabs(lo_)))
        return status_ = Status::Stalled;
      double xn = lo_ - glo_ * (hi_ - lo_) / (ghi_ - glo_);
      if (integer_) {
        xn = std::round(xn);
        xn = std::min(std::max(xn, lo_ + 1.0), hi_ - 1.0);
      }
      next_ = xn;
      return status_ = Status::Trial;
    }
    if (has_lo_) {    // every trial so far below the target: larger x
      if (x >= xmax_) return status_ = Status::Unreachable;
      double xn = x > 0 ? 2.0 * x : xmax_;
      if (have_step && secant > x) xn = std::min(secant, xn);
      if (failed_) xn = std::min(xn, 0.5 * (x + xmax_));    // bisect towards the frontier
      next_ = snap(std::min(xn, xmax_));
      if (next_ <= x) next_ = std::min(x + 1.0, xmax_);    // integer steps at small x
      return status_ = Status::Trial;
    }
    // every trial so far above the target: smaller x
    if (x <= xmin_) return status_ = Status::Unreachable;
    double xn = x > 0 && xmin_ >= 0 ? std::max(0.5 * x, xmin_) : 0.5 * (x + xmin_);
    if (have_step && secant < x) xn = std::max(secant, xn);
    next_ = snap(std::max(xn, xmin_));
    if (next_ >= x) next_ = std::max(x - 1.0, xmin_);
    return status_ = Status::Trial;
  }

  // x could not be tried (the packing could not place that many overlapping pairs): x and
  // everything above it is out of reach, the bracket narrows below it
  Status fail(double x)
  {
    ++trials_;
    failed_ = true;
    xmax_ = integer_ ? std::ceil(x) - 1.0 : x - 1e-9 * std::max(1.0, std::fabs(x));
    if (has_hi_ && hi_ > xmax_) has_hi_ = false;
    has_prev_ = false;
    const double base = has_lo_ ? lo_ : xmin_;
    if (xmax_ <= base) return status_ = Status::Unreachable;
    double xn = snap(0.5 * (base + xmax_));
    if (has_lo_ && xn <= lo_) xn = std::min(lo_ + 1.0, xmax_);
    if (xn <= base && has_lo_) return status_ = Status::Unreachable;
    next_ = xn;
    return status_ = Status::Trial;
  }

  double next() const { return next_; }
  double x_max() const { return xmax_; }
  Status status() const { return status_; }
  int trials() const { return trials_; }
  // the range of f the trials met (the ERROR of an unreachable target names it)
  double f_min() const { return fseen_lo_; }
  double f_max() const { return fseen_hi_; }

 private:
  double snap(double x) const { return integer_ ? std::round(x) : x; }

  double target_, tol_, xmin_, xmax_;
  double dfdx_ = 0.0;
  int slope_;
  bool integer_;
  bool has_lo_ = false, has_hi_ = false, has_prev_ = false, failed_ = false;
  double lo_ = 0, glo_ = 0, hi_ = 0, ghi_ = 0, xprev_ = 0, gprev_ = 0;
  int side_ = 0;    // which end the last trial replaced: -1 lo, +1 hi
  int trials_ = 0;
  double next_ = 0;
  Status status_ = Status::Trial;
  double fseen_lo_ = std::numeric_limits<double>::infinity();
  double fseen_hi_ = -std::numeric_limits<double>::infinity();
};

}    // namespace tropdem

#endif
