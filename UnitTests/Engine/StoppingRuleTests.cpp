#include "StoppingRule.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace disc;

TEST(StoppingRule, StopsOnceLHasStoppedDecreasingOverTheWindow)
{
  StoppingRule rule(3, 1e-4, 0);
  // l decreases quickly, then flattens: stop at the first k with l(k-3) - l(k) <= 1e-4.
  const double l[] = {NAN, 0.5, 0.3, 0.2, 0.15, 0.1, 0.10002, 0.10001, 0.1, 0.09999};
  int stoppedAt = -1;
  for (int k = 0; k < 10; k++)
  {
    if (rule.AddAndCheck(l[k]))
    {
      stoppedAt = k;
      break;
    }
  }
  // k = 8: l(5) - l(8) = 0 <= 1e-4; k = 7: l(4) - l(7) = 0.05 is not.
  EXPECT_EQ(stoppedAt, 8);
}

TEST(StoppingRule, NeverStopsOnUndefinedValuesOrBeforeTheWindow)
{
  StoppingRule rule(10, 1e-4, 0);
  for (int k = 0; k < 10; k++)
  {
    EXPECT_FALSE(rule.AddAndCheck(0.5));  // flat, but the window is not full yet
  }
  EXPECT_TRUE(rule.AddAndCheck(0.5));
  StoppingRule undefined(2, 1e-4, 0);
  for (int k = 0; k < 5; k++)
  {
    EXPECT_FALSE(undefined.AddAndCheck(NAN));
  }
}

TEST(StoppingRule, StopsWhenLRises)
{
  StoppingRule rule(2, 1e-4, 0);
  EXPECT_FALSE(rule.AddAndCheck(0.2));
  EXPECT_FALSE(rule.AddAndCheck(0.1));
  EXPECT_TRUE(rule.AddAndCheck(0.3));
}

TEST(StoppingRule, TheRelativeRuleStopsOnceTheFieldGrowsSlowly)
{
  // l = 1 / k: every update adds the same amount and the field grows as k, as on the coarse
  // level of the test bed's cases.
  StoppingRule relative(10, 1e-4, 0.105);
  StoppingRule published(10, 1e-4, 0);
  int relativeAt = -1, publishedAt = -1;
  for (int k = 1; k <= 2000 && (relativeAt < 0 || publishedAt < 0); k++)
  {
    if (relative.AddAndCheck(1.0 / k) && relativeAt < 0)
    {
      relativeAt = k;
    }
    if (published.AddAndCheck(1.0 / k) && publishedAt < 0)
    {
      publishedAt = k;
    }
  }
  // Relative: 10 / k <= 0.105 first at k = 96. Published: 10 / ((k - 10) k) <= 1e-4 first at k = 322.
  EXPECT_EQ(relativeAt, 96);
  EXPECT_EQ(publishedAt, 322);
  // Where l rises, both fire; the absolute epsilon stays the floor of the bound.
  EXPECT_TRUE(StopRuleFires(0.1, 0.11, 1e-4, 0.1));
  EXPECT_TRUE(StopRuleFires(1e-6, 0, 1e-4, 0.1));
  EXPECT_FALSE(StopRuleFires(0.5, 0.4, 1e-4, 0.1));
  EXPECT_TRUE(StopRuleFires(0.5, 0.46, 1e-4, 0.1));
}

TEST(StoppingRule, RecentHoldsTheLastWindowOfLOldestFirst)
{
  StoppingRule rule(3, 1e-4, 0);
  std::vector<double> recent = rule.Recent();
  ASSERT_EQ(recent.size(), 3u);
  EXPECT_TRUE(std::isnan(recent[0]) && std::isnan(recent[1]) && std::isnan(recent[2]));
  rule.AddAndCheck(0.5);
  rule.AddAndCheck(0.4);
  recent = rule.Recent();
  EXPECT_TRUE(std::isnan(recent[0]));
  EXPECT_EQ(recent[1], 0.5);
  EXPECT_EQ(recent[2], 0.4);
  rule.AddAndCheck(0.3);
  rule.AddAndCheck(0.2);
  EXPECT_EQ(rule.Recent(), (std::vector<double>{0.4, 0.3, 0.2}));
  // The rule of a back end continuing from Recent() decides as this one does: the NaN padding
  // stands for "window not yet full".
  EXPECT_FALSE(StopRuleFires(NAN, 0.2, 1e-4, 0));
  EXPECT_TRUE(StopRuleFires(0.2, 0.2, 1e-4, 0));
  EXPECT_FALSE(StopRuleFires(0.2, INFINITY, 1e-4, 0));
  EXPECT_FALSE(StopRuleFires(INFINITY, 0.2, 1e-4, 0));
}

TEST(StoppingRule, RelativeUpdateIsZeroWithoutMotionAndUndefinedForAZeroField)
{
  EXPECT_EQ(RelativeUpdate(0, 0), 0.0);
  EXPECT_TRUE(std::isnan(RelativeUpdate(1, 0)));
  EXPECT_DOUBLE_EQ(RelativeUpdate(1, 4), 0.25);
}
