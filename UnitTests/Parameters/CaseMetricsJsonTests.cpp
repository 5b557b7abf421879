// The metrics the job stores with each registration: the convergence log stays small on long runs
// and still covers every level from its first to its last iteration.
#include "CaseMetricsJson.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    // A run of `coarse` iterations on level 1, then `fine` on level 0, l(k) = 1 / k.
    std::vector<IterationRecord> Log(int coarse, int fine)
    {
      std::vector<IterationRecord> log;
      for (const auto& [level, count] : {std::pair<int, int>{1, coarse}, {0, fine}})
      {
        for (int k = 1; k <= count; k++)
        {
          IterationRecord r;
          r.level = level;
          r.iteration = k;
          r.l = 1.0 / k;
          log.push_back(r);
        }
      }
      return log;
    }
  }

  TEST(ConvergenceJson, AShortRunKeepsEveryIteration)
  {
    const Json::Value c = ConvergenceJson(Log(7, 3), 50);
    ASSERT_EQ(10u, c["Iteration"].size());
    EXPECT_EQ(1, c["Level"][0].asInt());
    EXPECT_EQ(7, c["Iteration"][6].asInt());
    EXPECT_EQ(0, c["Level"][7].asInt());
    EXPECT_DOUBLE_EQ(1.0 / 3, c["L"][9].asDouble());
    EXPECT_TRUE(c["MeanA"][0].isNull());  // demons: no intensity correction
  }

  TEST(ConvergenceJson, ALongLevelKeepsEvenlySpreadIterationsWithItsFirstAndLast)
  {
    // 3000 coarse iterations, 4 fine ones: 4 of the coarse kept (1, 1001, 2000, 3000), all fine.
    const Json::Value c = ConvergenceJson(Log(3000, 4), 4);
    ASSERT_EQ(8u, c["Iteration"].size());
    const int expected[] = {1, 1001, 2000, 3000, 1, 2, 3, 4};
    for (Json::ArrayIndex n = 0; n < 8; n++)
    {
      EXPECT_EQ(expected[n], c["Iteration"][n].asInt()) << n;
      EXPECT_EQ(n < 4 ? 1 : 0, c["Level"][n].asInt()) << n;
      EXPECT_DOUBLE_EQ(1.0 / expected[n], c["L"][n].asDouble()) << n;
    }
  }

  TEST(ConvergenceJson, TheDefaultKeepsALongRunSmall)
  {
    const Json::Value c = ConvergenceJson(Log(3000, 300));
    EXPECT_EQ(2 * kConvergencePointsPerLevel, c["L"].size());
  }
}
