// Stopping wakes every synchronous waiter and returns once they have answered.
#include "SynchronousWaits.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace disc
{
  TEST(SynchronousWaits, StopWakesTheWaitersAndWaitsForTheirAnswers)
  {
    SynchronousWaits waits;
    std::atomic<int> entered{0};
    std::atomic<int> answered{0};
    std::vector<std::thread> requests;
    const auto outcome = std::make_shared<JobOutcome>();  // two requests may wait on one job
    for (int n = 0; n < 2; n++)
    {
      requests.emplace_back([&] {
        const SynchronousWaits::Waiter waiter(waits, outcome);
        entered++;
        EXPECT_FALSE(outcome->WaitFor(600));  // woken by Stop, not after 600 s
        EXPECT_TRUE(outcome->Interrupted());
        std::this_thread::sleep_for(std::chrono::milliseconds(50));  // writing the answer
        answered++;
      });
    }
    while (entered < 2)
    {
      std::this_thread::yield();
    }
    waits.Stop(std::chrono::seconds(60));
    EXPECT_EQ(2, answered.load());  // Stop returned only once both had answered
    for (std::thread& request : requests)
    {
      request.join();
    }
  }

  TEST(SynchronousWaits, AWaiterComingAfterTheStopIsInterruptedAtOnce)
  {
    SynchronousWaits waits;
    waits.Stop(std::chrono::milliseconds(0));
    const auto outcome = std::make_shared<JobOutcome>();
    const SynchronousWaits::Waiter waiter(waits, outcome);
    EXPECT_FALSE(outcome->WaitFor(600));
    EXPECT_TRUE(outcome->Interrupted());
  }

  TEST(SynchronousWaits, StopIsBoundedWhenAWaiterDoesNotAnswer)
  {
    SynchronousWaits waits;
    const SynchronousWaits::Waiter stuck(waits, std::make_shared<JobOutcome>());
    waits.Stop(std::chrono::milliseconds(20));  // returns although `stuck` is still there
    SUCCEED();
  }
}
