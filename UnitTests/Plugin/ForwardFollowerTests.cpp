// A transfer that fails after its submission is reported once; one that succeeds, or that Orthanc
// no longer knows, is dropped silently; Stop is prompt.
#include "ForwardFollower.h"

#include <gtest/gtest.h>

#include <map>
#include <mutex>

namespace disc
{
  namespace
  {
    // Orthanc's jobs as the follower sees them, changed by the test.
    struct Jobs
    {
      std::mutex mutex;
      std::map<std::string, std::string> states;
      std::vector<std::string> reports;

      std::string State(const std::string& id, std::string& error)
      {
        std::lock_guard<std::mutex> lock(mutex);
        error = "connection refused";
        const auto found = states.find(id);
        return found == states.end() ? std::string() : found->second;
      }
    };

    // Waits (bounded) until the follower follows no more than `count` transfers.
    bool WaitUntilFollowing(const ForwardFollower& follower, size_t count)
    {
      for (int n = 0; n < 2000 && follower.Following() > count; n++)
      {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      return follower.Following() <= count;
    }
  }

  TEST(ForwardFollower, ReportsATransferThatFailsLaterOnce)
  {
    Jobs jobs;
    jobs.states = {{"ok", "Running"}, {"bad", "Pending"}, {"running", "Running"}};
    ForwardFollower follower([&](const std::string& id, std::string& error) { return jobs.State(id, error); },
                             [&](const std::string& cbct, const std::string& reason) {
                               std::lock_guard<std::mutex> lock(jobs.mutex);
                               jobs.reports.push_back(cbct + ": " + reason);
                             },
                             std::chrono::milliseconds(5));
    follower.Follow("ok", "cbct-1", "PEER");
    follower.Follow("bad", "cbct-2", "PEER");
    follower.Follow("running", "cbct-3", "PEER");
    follower.Follow("gone", "cbct-4", "PEER");  // unknown to Orthanc (e.g. pruned): dropped
    ASSERT_TRUE(WaitUntilFollowing(follower, 3));
    {
      std::lock_guard<std::mutex> lock(jobs.mutex);
      jobs.states["ok"] = "Success";
      jobs.states["bad"] = "Failure";
    }
    ASSERT_TRUE(WaitUntilFollowing(follower, 1));  // only "running" is left
    follower.Stop();
    ASSERT_EQ(1u, jobs.reports.size());
    const std::string& report = jobs.reports[0];
    EXPECT_NE(std::string::npos, report.find("cbct-2: results of CBCT cbct-2 not forwarded to PEER")) << report;
    EXPECT_NE(std::string::npos, report.find("transfer job bad failed: connection refused")) << report;
  }

  TEST(ForwardFollower, StopIsPromptAndLaterTransfersAreIgnored)
  {
    ForwardFollower follower([](const std::string&, std::string&) { return std::string("Running"); },
                             [](const std::string&, const std::string&) { FAIL() << "nothing failed"; },
                             std::chrono::hours(1));  // Stop must not wait for a poll
    follower.Follow("job", "cbct", "PEER");
    follower.Stop();
    follower.Follow("later", "cbct", "PEER");
    EXPECT_EQ(1u, follower.Following());
  }
}
