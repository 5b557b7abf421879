// The outcome a synchronous request waits on: bounded waits, first outcome kept, either side first.
#include "JobOutcome.h"

#include <gtest/gtest.h>

#include <thread>

namespace disc
{
  TEST(JobOutcome, WaitForGivesUpWhileTheJobRuns)
  {
    JobOutcome outcome;
    EXPECT_FALSE(outcome.WaitFor(0.05));
    outcome.Fail(ErrorKind::BadInput, "flat");
    EXPECT_TRUE(outcome.WaitFor(0.05));
    EXPECT_FALSE(outcome.Succeeded());
    EXPECT_EQ(ErrorKind::BadInput, outcome.Kind());
    EXPECT_EQ("flat", outcome.Message());
  }

  TEST(JobOutcome, AWaiterIsWokenByTheJobsEnd)
  {
    JobOutcome outcome;
    Json::Value content;
    content["Stage"] = "done";
    std::thread job([&] { outcome.Succeed(content); });
    EXPECT_TRUE(outcome.WaitFor(60));  // returns as soon as the job ends, not after 60 s
    job.join();
    EXPECT_TRUE(outcome.Succeeded());
    EXPECT_EQ("done", outcome.Content()["Stage"].asString());
  }

  TEST(JobOutcome, TheFirstOutcomeIsKept)
  {
    JobOutcome outcome;
    outcome.Succeed(Json::Value("first"));
    outcome.Fail(ErrorKind::Internal, "retried");
    EXPECT_TRUE(outcome.WaitFor(0));
    EXPECT_TRUE(outcome.Succeeded());
  }

  TEST(JobOutcome, InterruptWakesAWaiterWithoutAnOutcome)
  {
    JobOutcome outcome;
    std::thread stopping([&] { outcome.Interrupt(); });
    EXPECT_FALSE(outcome.WaitFor(600));  // returns when interrupted, not after 600 s
    stopping.join();
    EXPECT_TRUE(outcome.Interrupted());
    EXPECT_FALSE(outcome.WaitFor(600));  // later waits do not wait
    outcome.Succeed(Json::Value("late"));
    EXPECT_TRUE(outcome.WaitFor(600));  // the job's end still counts
  }
}
