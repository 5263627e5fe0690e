// tropdem — the preparation's equilibrium rule (equilibrium.h), values worked out by hand
#include "equilibrium.h"

#include <gtest/gtest.h>

#include <cmath>

using tropdem::as_substituted;
using tropdem::in_equilibrium;
using tropdem::stress_error;

TEST(Equilibrium, SubstitutionKeepsFifteenDigits)
{
  // 0.1 + 0.2 is 0.30000000000000004 in double: its 15 digits are 0.3
  EXPECT_NE(0.1 + 0.2, 0.3);
  EXPECT_EQ(as_substituted(0.1 + 0.2), 0.3);
  // the double just below 0.03 differs from it in the 17th digit
  const double below = std::nextafter(0.03, 0.0);
  EXPECT_LT(below, 0.03);
  EXPECT_EQ(as_substituted(below), 0.03);
  EXPECT_EQ(as_substituted(123456.789), 123456.789);
}

TEST(Equilibrium, UnbalancedForceRatioBelowTolerance)
{
  // no stress target (relaxation): the ratio decides, strictly below the tolerance
  EXPECT_TRUE(in_equilibrium(0.019, 0.02, 5, 1234.0, 0, 0.03));
  EXPECT_FALSE(in_equilibrium(0.02, 0.02, 5, 1234.0, 0, 0.03));
  EXPECT_FALSE(in_equilibrium(0.5, 0.02, 5, 0.0, 0, 0.03));
}

TEST(Equilibrium, NoContactLeftIsEquilibrium)
{
  // a relaxed cloud without contacts: the ratio (force / mean contact force) means nothing
  EXPECT_TRUE(in_equilibrium(1e300, 0.02, 0, 0.0, 0, 0.03));
  EXPECT_FALSE(in_equilibrium(1e300, 0.02, 1, 0.0, 0, 0.03));
}

TEST(Equilibrium, MeanStressWithinToleranceOfTarget)
{
  // P = 100 kPa, 3 %: 97 001 .. 102 999 Pa hold, 103 000 (3 % exactly) does not
  EXPECT_TRUE(in_equilibrium(0.01, 0.02, 50, 102999.0, 1e5, 0.03));
  EXPECT_TRUE(in_equilibrium(0.01, 0.02, 50, 97001.0, 1e5, 0.03));
  EXPECT_FALSE(in_equilibrium(0.01, 0.02, 50, 103000.0, 1e5, 0.03));
  EXPECT_FALSE(in_equilibrium(0.01, 0.02, 50, 96999.0, 1e5, 0.03));
  EXPECT_DOUBLE_EQ(stress_error(99000.0, 1e5), 0.01);
  // the stress alone does not make equilibrium, nor does the ratio alone
  EXPECT_FALSE(in_equilibrium(0.03, 0.02, 50, 1e5, 1e5, 0.03));
  // no target: the stress does not count
  EXPECT_EQ(stress_error(5e5, 0), 0.0);
}

TEST(Equilibrium, StressErrorComparedAtFifteenDigits)
{
  // p = 3.09, P = 3: (3.09 - 3)/3 is 0.029999999999999954 in double (3.09 is not exact), below
  // 0.03; at the 15 digits the decks compared it is 0.03, not below: no equilibrium
  const double raw = std::fabs(3.09 - 3.0) / 3.0;
  EXPECT_LT(raw, 0.03);
  EXPECT_EQ(stress_error(3.09, 3.0), 0.03);
  EXPECT_FALSE(in_equilibrium(0.01, 0.02, 50, 3.09, 3.0, 0.03));
  EXPECT_TRUE(in_equilibrium(0.01, 0.02, 50, 3.08, 3.0, 0.03));
}
