// The review cache builds each registration once, keeps the most recent ones, lets a slow build
// (a warm-up after a job) hold up no other registration, and retries after a failed build.
#include "Exception.h"
#include "ReviewCache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <future>
#include <map>
#include <mutex>
#include <thread>

namespace disc
{
  namespace
  {
    // Volumes whose CT grid's first size says which key built them.
    ReviewVolumes Tagged(int tag)
    {
      ReviewVolumes v;
      v.ct.geometry.size = {{tag, 1, 1}};
      return v;
    }
  }

  TEST(ReviewCache, BuildsOnceAndDropsTheLeastRecentlyUsed)
  {
    std::map<std::string, int> builds;
    ReviewCache cache(2, [&](const std::string& key) {
      builds[key]++;
      return Tagged(static_cast<int>(key.size()));
    });
    EXPECT_EQ(1, cache.Get("a")->ct.geometry.size[0]);
    EXPECT_EQ(2, cache.Get("bb")->ct.geometry.size[0]);
    cache.Get("a");          // "a" is the most recent again
    cache.Get("ccc");        // drops "bb"
    cache.Get("a");
    cache.Get("bb");         // built again, dropping "ccc"
    EXPECT_EQ(1, builds["a"]);
    EXPECT_EQ(2, builds["bb"]);
    EXPECT_EQ(1, builds["ccc"]);
  }

  TEST(ReviewCache, ASlowBuildHoldsUpOnlyTheRequestsForItsOwnRegistration)
  {
    std::mutex mutex;
    std::condition_variable changed;
    bool release = false;
    std::atomic<int> slowBuilds{0};
    std::atomic<bool> slowTimedOut{false};  // what a blocked Get("other") would make it do
    ReviewCache cache(3, [&](const std::string& key) {
      if (key == "slow")
      {
        slowBuilds++;
        std::unique_lock<std::mutex> lock(mutex);
        slowTimedOut = !changed.wait_for(lock, std::chrono::seconds(20), [&] { return release; });
      }
      return Tagged(key == "slow" ? 7 : 1);
    });
    auto first = std::async(std::launch::async, [&] { return cache.Get("slow"); });
    while (slowBuilds.load() == 0)  // the slow build has begun
    {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    auto second = std::async(std::launch::async, [&] { return cache.Get("slow"); });
    EXPECT_EQ(1, cache.Get("other")->ct.geometry.size[0]);  // answered while "slow" is still building
    {
      std::lock_guard<std::mutex> lock(mutex);
      release = true;
    }
    changed.notify_all();
    const auto built = first.get();
    EXPECT_EQ(7, built->ct.geometry.size[0]);
    EXPECT_EQ(built, second.get());  // the waiting request got the same volumes
    EXPECT_EQ(1, slowBuilds.load());
    EXPECT_FALSE(slowTimedOut.load());
  }

  TEST(ReviewCache, AFailedBuildIsReportedAndTriedAgain)
  {
    int calls = 0;
    ReviewCache cache(2, [&](const std::string&) {
      if (++calls == 1)
      {
        throw Exception(ErrorKind::NotFound, "The CBCT series of this registration is no longer in Orthanc");
      }
      return Tagged(3);
    });
    EXPECT_THROW(cache.Get("a"), Exception);
    EXPECT_EQ(3, cache.Get("a")->ct.geometry.size[0]);
    EXPECT_EQ(2, calls);
  }
}
