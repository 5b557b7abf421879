// The run context: progress by stage and its overall fraction, cancellation, stage seconds.
#include "Exception.h"
#include "RunContext.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace disc
{
  TEST(RunContext, AnEmptyContextDoesNothingAndIsNeverCancelled)
  {
    const RunContext context;
    context.Log(LogLevel::Error, "nobody listens");
    context.Report(Stage::Rigid, 0.5);
    EXPECT_FALSE(context.IsCancelled());
    EXPECT_NO_THROW(context.CheckCancel());
  }

  TEST(RunContext, ReportsClampedProgressAndThrowsOnceCancelled)
  {
    std::atomic<bool> cancel{false};
    std::vector<Progress> seen;
    const RunContext context(nullptr, [&](const Progress& p) { seen.push_back(p); }, &cancel);
    context.Report(Stage::Deformable, 1.5, 1, 7);
    ASSERT_EQ(1u, seen.size());
    EXPECT_EQ(Stage::Deformable, seen[0].stage);
    EXPECT_DOUBLE_EQ(1.0, seen[0].fraction);
    EXPECT_EQ(1, seen[0].level);
    EXPECT_EQ(7, seen[0].iteration);
    cancel = true;
    try
    {
      context.CheckCancel();
      FAIL() << "not cancelled";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(ErrorKind::Cancelled, e.GetKind());
    }
  }

  TEST(ProgressPlan, StagesFollowEachOtherAndOnlyThePlannedOnesCount)
  {
    const ProgressPlan cli({Stage::Rigid, Stage::Resample, Stage::Deformable});
    EXPECT_DOUBLE_EQ(0.0, cli.Overall({Stage::Rigid, 0}));
    EXPECT_DOUBLE_EQ(1.0, cli.Overall({Stage::Deformable, 1}));
    EXPECT_LT(cli.Overall({Stage::Rigid, 1}), cli.Overall({Stage::Deformable, 0.01}));
    EXPECT_LT(cli.Overall({Stage::Deformable, 0.2}), cli.Overall({Stage::Deformable, 0.3}));

    const ProgressPlan job({Stage::Download, Stage::Decode, Stage::Rigid, Stage::Resample, Stage::Deformable,
                            Stage::Propagation, Stage::Encode, Stage::Upload});
    EXPECT_GT(job.Overall({Stage::Rigid, 0}), 0.0);  // the download came first
    EXPECT_LT(job.Overall({Stage::Upload, 0}), 1.0);
    EXPECT_DOUBLE_EQ(1.0, job.Overall({Stage::Upload, 1}));
  }

  TEST(StageSeconds, AddsUpPerStageInTheOrderTheyRan)
  {
    StageSeconds seconds;
    seconds.Add(Stage::Rigid, 1.5);
    seconds.Add(Stage::Deformable, 2);
    seconds.Add(Stage::Rigid, 0.5);
    ASSERT_EQ(2u, seconds.entries.size());
    EXPECT_EQ(Stage::Rigid, seconds.entries[0].first);
    EXPECT_DOUBLE_EQ(2.0, seconds.Of(Stage::Rigid));
    EXPECT_DOUBLE_EQ(0.0, seconds.Of(Stage::Upload));
    EXPECT_STREQ("deformable", ToString(Stage::Deformable));
  }

  // The review station lists a record's stage seconds (a JSON object, sorted by key) in this order.
  TEST(Stage, AllStagesAreListedInTheOrderTheyRun)
  {
    std::vector<std::string> names;
    for (Stage stage : AllStages())
    {
      names.push_back(ToString(stage));
    }
    EXPECT_EQ((std::vector<std::string>{"download", "decode", "rigid", "resample", "deformable", "propagation",
                                        "encode", "upload"}),
              names);
  }
}
