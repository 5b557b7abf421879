#include "AutoTrigger.h"

#include "FakeStore.h"

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <vector>

namespace disc
{
  namespace
  {
    class AutoTriggerTest : public ::testing::Test
    {
    protected:
      AutoTriggerTest() :
        config_(DefaultConfiguration()),
        registry_(nullptr),
        trigger_(store_, config_, registry_, events_, [this](const RegistrationRequest& r) { Submitted(r); },
                 [this](LogLevel level, const std::string& message) {
                   std::lock_guard<std::mutex> lock(mutex_);
                   (level == LogLevel::Warning ? warnings_ : infos_).push_back(message);
                 })
      {
        store_.AddSeries("ct", "p1", "CT", "Planning", "Philips", "20240101000000");
        store_.AddSeries("cbct", "p1", "CT", "CBCT fx1", "Varian Medical Systems", "20240201000000");
        store_.AddSeries("cbct-alone", "p9", "CT", "CBCT fx1", "Varian Medical Systems");
        store_.AddSeries("rtdose", "p1", "RTDOSE", "Dose");
        StoredSeries& ours = store_.AddSeries("corrected", "p1", "CT", "DISC corrected CBCT", kOwnManufacturer);
        ours.imageType = "DERIVED\\SECONDARY\\AXIAL";
        store_.AddStructureSet("rt", "p1", "1.2.3.ct");
      }

      void Submitted(const RegistrationRequest& r)
      {
        std::lock_guard<std::mutex> lock(mutex_);
        submitted_.push_back(r);
        changed_.notify_all();
      }

      FakeStore store_;
      Configuration config_;
      ResultRegistry registry_;
      AutomationEvents events_;
      std::vector<std::string> warnings_;
      std::vector<std::string> infos_;
      std::mutex mutex_;
      std::condition_variable changed_;
      std::vector<RegistrationRequest> submitted_;
      AutoTrigger trigger_;
    };
  }

  TEST_F(AutoTriggerTest, ArrivingCbctIsRegisteredOnceToItsPlanningCt)
  {
    trigger_.Process("cbct");
    ASSERT_EQ(1u, submitted_.size());
    EXPECT_EQ("ct", submitted_[0].ct.id);
    EXPECT_EQ("cbct", submitted_[0].cbct.id);
    ASSERT_TRUE(submitted_[0].structureSet.has_value());
    EXPECT_EQ("rt", submitted_[0].structureSet->instanceId);

    // A second StableSeries (e.g. a late instance) does not register the same pair again.
    EXPECT_NE(std::string::npos, trigger_.Process("cbct").find("already registered"));
    EXPECT_EQ(1u, submitted_.size());
  }

  TEST_F(AutoTriggerTest, PairsInTheRegistryAreNotSubmitted)
  {
    Json::Value record(Json::objectValue);
    record["CT"] = "ct";
    record["CBCT"] = "cbct";
    record["Time"] = "20240101T000000";
    registry_.Add(record);
    trigger_.Process("cbct");
    EXPECT_TRUE(submitted_.empty());
  }

  TEST_F(AutoTriggerTest, IgnoresWhatIsNotANewCbct)
  {
    EXPECT_NE(std::string::npos, trigger_.Process("ct").find("not a CBCT"));
    EXPECT_NE(std::string::npos, trigger_.Process("rtdose").find("not a CBCT"));
    EXPECT_NE(std::string::npos, trigger_.Process("corrected").find("DISC output"));
    EXPECT_NE(std::string::npos, trigger_.Process("cbct-alone").find("no planning CT"));
    EXPECT_NE(std::string::npos, trigger_.Process("deleted").find("gone"));
    EXPECT_TRUE(submitted_.empty());
  }

  TEST_F(AutoTriggerTest, EverySkipIsAWarningAndAnEventWithItsReason)
  {
    trigger_.Process("ct");
    trigger_.Process("cbct-alone");
    trigger_.Process("corrected");  // our own output: not a candidate, no event
    trigger_.Process("cbct");       // submitted: no event
    trigger_.Process("cbct");       // already registered
    const Json::Value events = events_.ToJson();
    ASSERT_EQ(3u, events.size());
    // Newest first.
    EXPECT_EQ("cbct", events[0]["Series"].asString());
    EXPECT_NE(std::string::npos, events[0]["Reason"].asString().find("already registered"));
    EXPECT_EQ("cbct-alone", events[1]["Series"].asString());
    EXPECT_NE(std::string::npos, events[1]["Reason"].asString().find("no planning CT"));
    EXPECT_EQ("ct", events[2]["Series"].asString());
    EXPECT_NE(std::string::npos, events[2]["Reason"].asString().find("not a CBCT"));
    for (const Json::Value& event : events)
    {
      EXPECT_EQ("skipped", event["Outcome"].asString());
      EXPECT_EQ(15u, event["Time"].asString().size());
    }
    EXPECT_EQ(3u, warnings_.size());
    EXPECT_EQ(2u, infos_.size());
  }

  TEST_F(AutoTriggerTest, ACorrectedCbctForwardedByAnotherServerIsNotRegistered)
  {
    // Our corrected CBCT keeps the scanner's manufacturer; the registry of this server does not
    // know it.
    StoredSeries& forwarded = store_.AddSeries("forwarded", "p1", "CT", "DISC corrected CBCT of CBCT fx1 (series 7)",
                                               "Varian Medical Systems");
    forwarded.imageType = "DERIVED\\SECONDARY\\AXIAL";
    EXPECT_NE(std::string::npos, trigger_.Process("forwarded").find("DISC output"));
    EXPECT_TRUE(submitted_.empty());
  }

  TEST_F(AutoTriggerTest, AnnouncedOutputsAreIgnoredBeforeTheyAreRecorded)
  {
    StoredSeries& corrected = store_.AddSeries("corrected-2", "p1", "CT", "CBCT corrected", "Varian Medical Systems");
    registry_.AnnounceOutputSeries(corrected.seriesInstanceUid);
    EXPECT_NE(std::string::npos, trigger_.Process("corrected-2").find("DISC output"));
    EXPECT_TRUE(submitted_.empty());
  }

  TEST_F(AutoTriggerTest, WorkerThreadProcessesTheQueue)
  {
    trigger_.Start();
    trigger_.Enqueue("ct");
    trigger_.Enqueue("cbct");
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ASSERT_TRUE(changed_.wait_for(lock, std::chrono::seconds(10), [this] { return !submitted_.empty(); }));
    }
    trigger_.Stop();
    ASSERT_EQ(1u, submitted_.size());
    EXPECT_EQ("cbct", submitted_[0].cbct.id);
  }
}
