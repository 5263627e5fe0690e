// tropdem — a calibration search as the deck runs it (calibration.h): inactive, reached,
// stalled, the trial limit after a result and after a trial that could not be run
#include "calibration.h"

#include <gtest/gtest.h>

using tropdem::Calibration;
using Status = Calibration::Status;
using End = Calibration::End;

TEST(Calibration, InactiveIsDoneAtOnceWithItsOneTrial)
{
  // no target asked for: the option's value is the one trial, outside the range it may be
  Calibration c(0.71, 0.01, 1, 200, -1, true, 0, false, 12);
  EXPECT_EQ(c.status(), Status::Done);
  EXPECT_EQ(c.end(), End::Inactive);
  EXPECT_FALSE(c.active());
  EXPECT_EQ(c.next(), 0.0);
  EXPECT_EQ(c.trials(), 0);
}

TEST(Calibration, ReachedKeepsTheTrialWithinTolerance)
{
  // f = 0.5 + x, target 0.71: the first trial 0.2 gives 0.7, within 0.02
  Calibration c(0.71, 0.02, 0, 6.4, +1, false, 0.2, true, 12);
  ASSERT_EQ(c.status(), Status::Trial);
  EXPECT_EQ(c.next(), 0.2);
  EXPECT_EQ(c.result(0.2, 0.7), Status::Done);
  EXPECT_EQ(c.end(), End::Reached);
  EXPECT_EQ(c.next(), 0.2);
  EXPECT_EQ(c.kept_value(), 0.7);
  EXPECT_EQ(c.trials(), 1);
}

TEST(Calibration, LimitAfterResultsKeepsTheLastTrial)
{
  // f = 0.5 + x never within 1e-12 of 0.71 at the trials 0.05, 0.1 (doubling below the
  // target): the limit of 2 ends it with the last one, whose state the deck holds
  Calibration c(0.71, 1e-12, 0, 6.4, +1, false, 0.05, true, 2);
  EXPECT_EQ(c.result(0.05, 0.55), Status::Trial);
  EXPECT_DOUBLE_EQ(c.next(), 0.1);
  EXPECT_EQ(c.result(0.1, 0.6), Status::Done);
  EXPECT_EQ(c.end(), End::Limit);
  EXPECT_EQ(c.next(), 0.1);
  EXPECT_EQ(c.kept_value(), 0.6);
}

TEST(Calibration, WithoutLimitItGoesOn)
{
  Calibration c(0.71, 1e-12, 0, 6.4, +1, false, 0.05, true, 0);
  EXPECT_EQ(c.result(0.05, 0.55), Status::Trial);
  EXPECT_EQ(c.result(0.1, 0.6), Status::Trial);
  EXPECT_EQ(c.end(), End::None);
}

TEST(Calibration, StalledBetweenNeighbouringCountsKeepsTheLastTrial)
{
  // a fine share that jumps from 0.9 (49 pairs and fewer) to 0.8 (50 and more), target 0.85:
  // no count within 0.01; the bracket closes on 49 | 50 and the search keeps its last trial
  auto f = [](double x) { return x < 50 ? 0.9 : 0.8; };
  Calibration c(0.85, 0.01, 1, 200, -1, true, 120, true, 0);
  double x = c.next();
  int n = 0;
  while (c.result(x, f(x)) == Status::Trial && ++n < 40) x = c.next();
  ASSERT_EQ(c.status(), Status::Done);
  EXPECT_EQ(c.end(), End::Stalled);
  EXPECT_EQ(c.next(), x);
  EXPECT_EQ(c.kept_value(), f(x));
  EXPECT_TRUE(x == 49 || x == 50);
}

TEST(Calibration, LimitAfterAFailKeepsTheClosestTrialThatRan)
{
  // slope -1, target 0.5: 120 gives 0.8 (above: more pairs next, doubled to 200 = max),
  // 200 gives 0.6 (closer), then the next count cannot be placed and the limit of 3 is
  // reached: the kept trial is 200, the closest to the target that ran (the deck runs it again)
  Calibration c(0.5, 0.01, 1, 200, -1, true, 120, true, 3);
  EXPECT_EQ(c.result(120, 0.8), Status::Trial);
  EXPECT_EQ(c.next(), 200);
  EXPECT_EQ(c.result(200, 0.6), Status::Unreachable);    // at max and still above: out of reach
  Calibration d(0.5, 0.01, 1, 400, -1, true, 120, true, 3);
  EXPECT_EQ(d.result(120, 0.8), Status::Trial);
  EXPECT_EQ(d.next(), 240);
  EXPECT_EQ(d.result(240, 0.6), Status::Trial);
  const double third = d.next();
  EXPECT_GT(third, 240);
  EXPECT_EQ(d.fail(third), Status::Done);
  EXPECT_EQ(d.end(), End::Limit);
  EXPECT_EQ(d.next(), 240);
  EXPECT_EQ(d.kept_value(), 0.6);
}

TEST(Calibration, LimitWithNoTrialThatRanIsUnreachable)
{
  Calibration c(0.5, 0.01, 1, 400, -1, true, 120, true, 1);
  EXPECT_EQ(c.fail(120), Status::Unreachable);
  EXPECT_EQ(c.end(), End::Limit);
}

TEST(Calibration, FailNarrowsBelowTheCountThatCannotBePlaced)
{
  // 120 gives 0.8 (target 0.5, more pairs), 240 cannot be placed: the next lies between
  Calibration c(0.5, 0.01, 1, 400, -1, true, 120, true, 0);
  c.result(120, 0.8);
  EXPECT_EQ(c.fail(240), Status::Trial);
  EXPECT_GT(c.next(), 120);
  EXPECT_LT(c.next(), 240);
  EXPECT_EQ(c.x_max(), 239);
}

TEST(Calibration, TargetOutOfReachIsUnreachable)
{
  // e rises with mu but stays below 1.5 up to mu_max = 1: 0.4, 0.8, 1 all too dense
  Calibration c(1.5, 0.01, 0, 1, +1, false, 0.4, true, 12);
  EXPECT_EQ(c.result(0.4, 1.05), Status::Trial);
  EXPECT_EQ(c.next(), 0.8);
  EXPECT_EQ(c.result(0.8, 1.08), Status::Trial);
  EXPECT_EQ(c.next(), 1.0);
  EXPECT_EQ(c.result(1.0, 1.084), Status::Unreachable);
  EXPECT_EQ(c.f_min(), 1.05);
  EXPECT_EQ(c.f_max(), 1.084);
}
