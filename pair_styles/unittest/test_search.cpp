// tropdem — the calibration search (root_search.h) on functions whose roots are known
#include "root_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

using tropdem::RootSearch;
using Status = RootSearch::Status;

namespace {

// runs the search from x0 until it stops (at most max_trials); returns the number of trials
int run(RootSearch &s, double x0, const std::function<double(double)> &f, int max_trials = 60)
{
  double x = s.start(x0);
  for (int i = 0; i < max_trials; ++i) {
    if (s.result(x, f(x)) != Status::Trial) return s.trials();
    x = s.next();
  }
  return s.trials();
}

// plain bisection of the old prepare.in (first trial x0, bracket doubled, then halves)
int bisection_trials(double x0, double target, double tol, double xmax,
                     const std::function<double(double)> &f)
{
  double lo = 0.0, hi = x0;
  bool bisect = false;
  for (int n = 1; n < 100; ++n) {
    const double x = bisect ? 0.5 * (lo + hi) : hi;
    const double v = f(x);
    if (std::fabs(v - target) < tol) return n;
    if (!bisect && v < target) {
      lo = hi;
      hi = std::min(2 * hi, xmax);
      continue;
    }
    bisect = true;
    if (v > target) hi = x; else lo = x;
  }
  return 100;
}

}    // namespace

TEST(RootSearch, FirstTrialWithinToleranceIsDone)
{
  RootSearch s(0.71, 0.01, 0.0, 6.4, +1, false);
  EXPECT_EQ(run(s, 0.3, [](double) { return 0.715; }), 1);
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_DOUBLE_EQ(s.next(), 0.3);
}

TEST(RootSearch, LinearIsExactOnceBracketed)
{
  // f = 0.5 + x: root 0.21. Start 0.05 (below), doubled to 0.1, 0.2, 0.4 (above), then the
  // regula falsi step through (0.2, 0.7) and (0.4, 0.9) lands on the root
  RootSearch s(0.71, 1e-9, 0.0, 6.4, +1, false);
  const int n = run(s, 0.05, [](double x) { return 0.5 + x; });
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_NEAR(s.next(), 0.21, 1e-9);
  EXPECT_LE(n, 5);
}

TEST(RootSearch, SecantBeforeTheBracket)
{
  // both first trials above the target of a linear f: the secant through them reaches the
  // root at once instead of halving again (0.4 -> 0.2 -> secant 0.1)
  RootSearch s(0.71, 1e-9, 0.0, 6.4, +1, false);
  const int n = run(s, 0.4, [](double x) { return 0.61 + x; });
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_NEAR(s.next(), 0.1, 1e-12);
  EXPECT_EQ(n, 3);
}

TEST(RootSearch, SaturatingVoidRatioFewerTrialsThanBisection)
{
  // an e(mu_comp) of the shape the compactions give: rising from 0.60 and saturating
  const auto e = [](double mu) { return 0.60 + 0.30 * (1.0 - std::exp(-mu / 0.25)); };
  for (double target : {0.62, 0.71, 0.82}) {
    RootSearch s(target, 0.01, 0.0, 6.4, +1, false);
    const int n = run(s, 0.4, e);
    ASSERT_EQ(s.status(), Status::Done) << target;
    EXPECT_LT(std::fabs(e(s.next()) - target), 0.01) << target;
    EXPECT_LE(n, bisection_trials(0.4, target, 0.01, 6.4, e)) << target;
  }
}

TEST(RootSearch, IllinoisDoesNotStickOnAConvexFunction)
{
  // plain regula falsi keeps one end of x^10 on [0, 1] for dozens of steps
  RootSearch s(0.5, 1e-6, 0.0, 1.0, +1, false);
  const int n = run(s, 1.0, [](double x) { return std::pow(x, 10); }, 200);
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_NEAR(s.next(), std::pow(0.5, 0.1), 1e-5);
  EXPECT_LE(n, 20);
}

TEST(RootSearch, DecreasingIntegerCount)
{
  // fine share falling with the number of overlapping pairs: f = 0.95 - 1e-4 n, root n = 2400
  RootSearch s(0.71, 0.01, 1.0, 2550.0, -1, true);
  run(s, 500.0, [](double n) { return 0.95 - 1e-4 * n; });
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_EQ(s.next(), std::round(s.next()));
  EXPECT_LT(std::fabs(0.95 - 1e-4 * s.next() - 0.71), 0.01);
}

TEST(RootSearch, UnreachableAtTheLimitNamesTheRange)
{
  // f stays below the target up to xmax: doubling reaches xmax, then the search gives up
  RootSearch s(0.71, 0.01, 0.0, 6.4, +1, false);
  const int n = run(s, 0.4, [](double x) { return 0.6 + 0.001 * x; });
  EXPECT_EQ(s.status(), Status::Unreachable);
  EXPECT_EQ(n, 5);    // 0.4, 0.8, 1.6, 3.2 and 6.4, the limit
  EXPECT_NEAR(s.f_max(), 0.6064, 1e-12);
  EXPECT_NEAR(s.f_min(), 0.6004, 1e-12);
}

TEST(RootSearch, IntegerStepWithNoCountInTolerance)
{
  // a jump between 9 and 10 over the target band: no count reaches it
  RootSearch s(0.70, 0.01, 1.0, 1000.0, -1, true);
  run(s, 4.0, [](double n) { return n < 10 ? 0.80 : 0.60; });
  EXPECT_EQ(s.status(), Status::Stalled);
}

TEST(RootSearch, StepsDownTowardsTheMinimum)
{
  // decreasing f started far too high: trials go down, never below xmin
  RootSearch s(0.5, 1e-3, 2.0, 100.0, -1, false);
  double x = s.start(50.0);
  while (s.result(x, 1.0 / x) == Status::Trial) {
    x = s.next();
    ASSERT_GE(x, 2.0);
  }
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_NEAR(1.0 / s.next(), 0.5, 1e-3);
}

TEST(RootSearch, AnUnplaceableCountNarrowsTheBracket)
{
  // fine share 0.95 - 1e-4 n, root 2400, but no more than 1800 pairs can be placed: the
  // doubling from 500 fails at 2000, the search narrows below it and ends unreachable at the
  // largest count that places, having met fine shares down to f(1999)
  RootSearch s(0.71, 0.01, 1.0, 2550.0, -1, true);
  const auto f = [](double n) { return 0.95 - 1e-4 * n; };
  double x = s.start(500.0);
  int placed_max = 0;
  for (int i = 0; i < 60; ++i) {
    const Status st = x > 1800 ? s.fail(x) : s.result(x, f(x));
    if (x <= 1800) placed_max = std::max(placed_max, static_cast<int>(x));
    if (st != Status::Trial) break;
    ASSERT_GT(x, 0.0);
    x = s.next();
  }
  EXPECT_EQ(s.status(), Status::Unreachable);
  EXPECT_LE(s.trials(), 16);    // the frontier is bisected, not approached one count a trial
  EXPECT_EQ(placed_max, 1800);
  EXPECT_EQ(s.x_max(), 1800.0);
  EXPECT_NEAR(s.f_min(), f(1800), 1e-12);
}

TEST(RootSearch, AFailureBelowTheRootStillFindsIt)
{
  // root 2400 reachable (placement fails only above 3000): one failure on the way up
  RootSearch s(0.71, 0.01, 1.0, 5000.0, -1, true);
  const auto f = [](double n) { return 0.95 - 1e-4 * n; };
  double x = s.start(2000.0);
  for (int i = 0; i < 60; ++i) {
    const Status st = x > 3000 ? s.fail(x) : s.result(x, f(x));
    if (st != Status::Trial) break;
    x = s.next();
  }
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_LT(std::fabs(f(s.next()) - 0.71), 0.01);
  EXPECT_LE(s.next(), 3000.0);
}

TEST(RootSearch, ExpectedSlopeSolvesLinearInTwoTrials)
{
  // f = 0.5 + 0.8 x, root 0.2625: from 0.4 (f 0.82) the Newton step with dfdx 0.8 is
  // 0.4 - 0.11 / 0.8 = 0.2625 exactly; without it the search halves to 0.2 first
  auto f = [](double x) { return 0.5 + 0.8 * x; };
  RootSearch with(0.71, 1e-9, 0.0, 6.4, +1, false);
  with.set_dfdx(0.8);
  EXPECT_EQ(run(with, 0.4, f), 2);
  EXPECT_NEAR(with.next(), 0.2625, 1e-12);
  RootSearch without(0.71, 1e-9, 0.0, 6.4, +1, false);
  EXPECT_EQ(run(without, 0.4, f), 3);
}

TEST(RootSearch, ExpectedSlopeStepIsBoundedToAFactorTwo)
{
  // a hint ten times too small asks for x = 0.4 - 0.11 / 0.08 < 0: the step stops at 0.2
  RootSearch s(0.71, 1e-9, 0.0, 6.4, +1, false);
  s.set_dfdx(0.08);
  s.start(0.4);
  ASSERT_EQ(s.result(0.4, 0.82), Status::Trial);
  EXPECT_DOUBLE_EQ(s.next(), 0.2);
  // below the target: at most doubled
  RootSearch u(0.71, 1e-9, 0.0, 6.4, +1, false);
  u.set_dfdx(0.08);
  u.start(0.1);
  ASSERT_EQ(u.result(0.1, 0.58), Status::Trial);
  EXPECT_DOUBLE_EQ(u.next(), 0.2);
}

TEST(RootSearch, WrongExpectedSlopeStillConverges)
{
  // a falling fine share f = 0.9 - 0.6 x^2 (root sqrt(0.19 / 0.6) = 0.5627) with a hint five
  // times too steep: the search still ends within the tolerance
  auto f = [](double x) { return 0.9 - 0.6 * x * x; };
  RootSearch s(0.71, 1e-4, 0.05, 0.45 * 2, -1, false);
  s.set_dfdx(-6.0);
  const int n = run(s, 0.35, f);
  EXPECT_EQ(s.status(), Status::Done);
  EXPECT_NEAR(f(s.next()), 0.71, 1e-4);
  EXPECT_LE(n, 8);
}
