#include "ResultRegistry.h"

#include "FakeResultStore.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    Json::Value Parameters(int levels)
    {
      Json::Value p(Json::objectValue);
      p["Levels"] = levels;
      return p;
    }

    ResultRegistry::ClaimRequest Request(const std::string& ct, const std::string& cbct, size_t instances,
                                         bool automatic = false, int levels = 2)
    {
      ResultRegistry::ClaimRequest r;
      r.key = MakeRegistrationKey(ct, cbct, "rt", Parameters(levels), instances);
      r.ct = ct;
      r.cbct = cbct;
      r.patient = "p1";
      r.patientId = "PID-1";
      r.automatic = automatic;
      return r;
    }

    Json::Value Record(const std::string& corrected, const std::string& time)
    {
      Json::Value r(Json::objectValue);
      r["CorrectedCBCT"] = corrected;
      r["RegistrationSeries"] = "reg-" + corrected;
      r["RTSTRUCTSeries"] = Json::Value();
      r["Time"] = time;
      return r;
    }

    // Claims, journals and commits one registration; returns its entry id.
    std::string Register(ResultRegistry& registry, const ResultRegistry::ClaimRequest& request,
                         const std::string& corrected, const std::string& time)
    {
      const ResultRegistry::Claim claim = registry.ClaimRegistration(request);
      EXPECT_TRUE(claim.isNew);
      EXPECT_TRUE(registry.BeginCommit(claim.entry.id, {"uid-" + corrected}));
      EXPECT_TRUE(registry.Commit(claim.entry.id, Record(corrected, time)));
      return claim.entry.id;
    }
  }

  TEST(ResultRegistry, TheSameContentIsClaimedOnceWhileRunningAndOnceDone)
  {
    ResultRegistry registry(nullptr, nullptr);
    const ResultRegistry::Claim first = registry.ClaimRegistration(Request("ct", "cbct", 7));
    ASSERT_TRUE(first.isNew);
    EXPECT_EQ(EntryState::Queued, first.entry.state);

    // REST right after upload, then the automation: the running entry answers both.
    ResultRegistry::Claim repeat = registry.ClaimRegistration(Request("ct", "cbct", 7, true));
    EXPECT_FALSE(repeat.isNew);
    EXPECT_EQ(first.entry.id, repeat.entry.id);

    ASSERT_TRUE(registry.BeginCommit(first.entry.id, {"uid-out"}));
    ASSERT_TRUE(registry.Commit(first.entry.id, Record("out", "20240101T000000")));
    repeat = registry.ClaimRegistration(Request("ct", "cbct", 7));
    EXPECT_FALSE(repeat.isNew);
    EXPECT_EQ(EntryState::Committed, repeat.entry.state);

    ResultRegistry::ClaimRequest forced = Request("ct", "cbct", 7);
    forced.force = true;
    EXPECT_TRUE(registry.ClaimRegistration(forced).isNew);

    // Other content: other parameters, another CT.
    EXPECT_TRUE(registry.ClaimRegistration(Request("ct", "cbct", 7, false, 3)).isNew);
    EXPECT_TRUE(registry.ClaimRegistration(Request("ct2", "cbct", 7)).isNew);
  }

  TEST(ResultRegistry, AFailedOrCancelledRegistrationIsRetriedByAPersonNotByTheAutomation)
  {
    ResultRegistry registry(nullptr, nullptr);
    const std::string failed = registry.ClaimRegistration(Request("ct", "cbct", 7)).entry.id;
    registry.Fail(failed, "broken");
    EXPECT_FALSE(registry.ClaimRegistration(Request("ct", "cbct", 7, true)).isNew);
    const ResultRegistry::Claim retry = registry.ClaimRegistration(Request("ct", "cbct", 7));
    EXPECT_TRUE(retry.isNew);
    registry.Cancel(retry.entry.id);
    EXPECT_FALSE(registry.ClaimRegistration(Request("ct", "cbct", 7, true)).isNew);
    EXPECT_TRUE(registry.ClaimRegistration(Request("ct", "cbct", 7)).isNew);
  }

  TEST(ResultRegistry, OnlyCommittedRegistrationsAreVisible)
  {
    ResultRegistry registry(nullptr, nullptr);
    const std::string id = registry.ClaimRegistration(Request("ct", "cbct", 7)).entry.id;
    StoredSeries corrected;
    corrected.id = "out";
    corrected.seriesInstanceUid = "uid-out";
    EXPECT_FALSE(registry.IsOutput(corrected));

    ASSERT_TRUE(registry.BeginCommit(id, {"uid-out"}));
    EXPECT_TRUE(registry.IsOutput(corrected));  // being uploaded: not a CBCT to register
    EXPECT_EQ(0u, registry.List("", "").size());
    EXPECT_EQ(0u, registry.ForSeries("cbct").size());
    EXPECT_EQ(0u, registry.Size());

    ASSERT_TRUE(registry.Commit(id, Record("out", "20240101T000000")));
    EXPECT_EQ(1u, registry.Size());
    EXPECT_EQ(1u, registry.ForSeries("out").size());
    EXPECT_EQ(1u, registry.ForSeries("reg-out").size());
    EXPECT_EQ(1u, registry.ForSeries("ct").size());
    EXPECT_EQ("committed", registry.List("", "")[0]["State"].asString());
    corrected.seriesInstanceUid.clear();
    EXPECT_TRUE(registry.IsOutput(corrected));  // known by its Orthanc identifier now

    EXPECT_FALSE(registry.Commit(id, Record("out", "20240101T000000")));  // only from committing
  }

  TEST(ResultRegistry, ListsNewestFirstWithFilters)
  {
    ResultRegistry registry(nullptr, nullptr);
    Register(registry, Request("ct", "cbct1", 5), "out1", "20240101T000000");
    Register(registry, Request("ct", "cbct2", 5), "out2", "20240102T000000");
    ResultRegistry::ClaimRequest other = Request("ctB", "cbct3", 5);
    other.patient = "p2";
    other.patientId = "PID-2";
    Register(registry, other, "out3", "20240103T000000");

    const Json::Value all = registry.List("", "");
    ASSERT_EQ(3u, all.size());
    EXPECT_EQ("out3", all[0]["CorrectedCBCT"].asString());
    EXPECT_EQ("out1", all[2]["CorrectedCBCT"].asString());
    EXPECT_EQ(2u, registry.List("p1", "").size());
    EXPECT_EQ(2u, registry.List("PID-1", "").size());
    EXPECT_EQ(1u, registry.List("p1", "cbct2").size());
    EXPECT_EQ(0u, registry.List("p2", "cbct2").size());
  }

  TEST(ResultRegistry, ASeriesThatGrewIsRegisteredAgainAndSupersedesTheOlderResult)
  {
    ResultRegistry registry(nullptr, nullptr);
    const std::string seven = Register(registry, Request("ct", "cbct", 7), "out7", "20240101T000000");
    const std::string fourteen = Register(registry, Request("ct", "cbct", 14), "out14", "20240101T000100");
    const Json::Value listed = registry.List("", "cbct");
    ASSERT_EQ(2u, listed.size());
    EXPECT_EQ("committed", listed[0]["State"].asString());
    EXPECT_EQ("superseded", listed[1]["State"].asString());
    EXPECT_EQ(fourteen, listed[1]["SupersededBy"].asString());
    EXPECT_EQ(seven, listed[1]["Entry"].asString());
  }

  TEST(ResultRegistry, TheNewerClaimWinsWhicheverJobCommitsFirst)
  {
    ResultRegistry registry(nullptr, nullptr);
    const std::string older = registry.ClaimRegistration(Request("ct", "cbct", 7)).entry.id;
    const std::string newer = registry.ClaimRegistration(Request("ct", "cbct", 14)).entry.id;
    ASSERT_TRUE(registry.BeginCommit(newer, {"u14"}));
    ASSERT_TRUE(registry.Commit(newer, Record("out14", "20240101T000000")));
    ASSERT_TRUE(registry.BeginCommit(older, {"u7"}));
    ASSERT_TRUE(registry.Commit(older, Record("out7", "20240101T000100")));
    EXPECT_EQ(EntryState::Superseded, registry.Find(older)->state);
    EXPECT_EQ(EntryState::Committed, registry.Find(newer)->state);
  }

  TEST(ResultRegistry, LivesInTheCbctsMetadataAndIsLoadedThroughTheIndex)
  {
    FakeResultStore store;
    store.AddSeries("cbct", "1.2.cbct");
    store.AddSeries("cbct2", "1.2.cbct2");
    std::string index;
    ResultRegistry registry(&store, [&](const std::string& text) { index = text; });
    const std::string done = Register(registry, Request("ct", "cbct", 7), "out", "20240101T000000");
    const std::string running = registry.ClaimRegistration(Request("ct", "cbct2", 7)).entry.id;
    EXPECT_NE(std::string::npos, store.Metadata("cbct", kCbctRegistrationsMetadata).find(done));
    EXPECT_NE(std::string::npos, store.Metadata("cbct2", kCbctRegistrationsMetadata).find(running));
    registry.SetLastChange(12);  // the index is saved with the change log's position...

    ResultRegistry restored(&store, nullptr);
    ASSERT_TRUE(restored.Load(index));
    EXPECT_EQ(0, restored.LastChange());  // ...but not beyond where the running claim began
    EXPECT_EQ(1u, restored.Size());
    ASSERT_EQ(1u, restored.Live().size());
    EXPECT_EQ(running, restored.Live()[0].id);
    EXPECT_FALSE(restored.ClaimRegistration(Request("ct", "cbct", 7, true)).isNew);

    // A CBCT deleted while the plugin was stopped takes its registrations along.
    store.DeleteSeries("cbct2");
    ResultRegistry again(&store, nullptr);
    ASSERT_TRUE(again.Load(index));
    EXPECT_TRUE(again.Live().empty());
    EXPECT_FALSE(again.Load("[]"));  // the version 1 format (a list of records)
  }

  TEST(ResultRegistry, FollowsDeletions)
  {
    FakeResultStore store;
    store.AddSeries("cbct", "1.2.cbct");
    store.AddSeries("cbct2", "1.2.cbct2");
    ResultRegistry registry(&store, nullptr);
    Register(registry, Request("ct", "cbct", 7), "out", "20240101T000000");
    Register(registry, Request("ct", "cbct2", 7), "out2", "20240101T000000");

    // Deleting an output: the registration is no longer listed, once saved also in the metadata.
    EXPECT_TRUE(registry.OnSeriesDeleted("reg-out"));
    EXPECT_EQ(1u, registry.Size());
    EXPECT_NE(std::string::npos, store.Metadata("cbct", kCbctRegistrationsMetadata).find("reg-out"));
    registry.SaveChanges();
    EXPECT_EQ("", store.Metadata("cbct", kCbctRegistrationsMetadata));

    // Deleting a CBCT: its registrations go, and a new arrival registers it again.
    store.DeleteSeries("cbct2");
    EXPECT_TRUE(registry.OnSeriesDeleted("cbct2"));
    EXPECT_EQ(0u, registry.Size());
    store.AddSeries("cbct2", "1.2.cbct2");
    EXPECT_TRUE(registry.ClaimRegistration(Request("ct", "cbct2", 7, true)).isNew);
    EXPECT_FALSE(registry.OnSeriesDeleted("unrelated"));
  }

  TEST(ResultRegistry, NothingIsUploadedForACbctDeletedDuringTheJob)
  {
    FakeResultStore store;
    store.AddSeries("cbct", "1.2.cbct");
    ResultRegistry registry(&store, nullptr);
    const std::string id = registry.ClaimRegistration(Request("ct", "cbct", 7)).entry.id;
    store.DeleteSeries("cbct");
    EXPECT_FALSE(registry.BeginCommit(id, {"uid"}));
  }

  TEST(ResultRegistry, EntriesRoundTripThroughJson)
  {
    RegistrationEntry entry;
    entry.id = "e1";
    entry.key = MakeRegistrationKey("ct", "cbct", "", Parameters(2), 3);
    entry.ct = "ct";
    entry.cbct = "cbct";
    entry.state = EntryState::Committing;
    entry.sequence = 42;
    entry.outputUids = {"a", "b"};
    RegistrationEntry back;
    ASSERT_TRUE(EntryFromJson(back, EntryToJson(entry)));
    EXPECT_EQ(entry.key, back.key);
    EXPECT_EQ(entry.key.base, back.key.base);
    EXPECT_EQ(EntryState::Committing, back.state);
    EXPECT_EQ(42u, back.sequence);
    EXPECT_EQ(entry.outputUids, back.outputUids);
    Json::Value broken = EntryToJson(entry);
    broken["State"] = "unknown";
    EXPECT_FALSE(EntryFromJson(back, broken));
  }

  TEST(ResultRegistry, TheSavedPositionWaitsForThisNodesRunningClaims)
  {
    FakeResultStore store;
    store.AddSeries("cbct", "1.2.cbct");
    std::string index;
    ResultRegistry registry(&store, [&](const std::string& text) { index = text; });
    registry.SetLastChange(5);
    const std::string id = registry.ClaimRegistration(Request("ct", "cbct", 7)).entry.id;
    registry.SetLastChange(9);
    ResultRegistry restored(&store, nullptr);
    ASSERT_TRUE(restored.Load(index));
    EXPECT_EQ(5, restored.LastChange());  // a start after a crash looks at what the job uploaded
    ASSERT_TRUE(registry.BeginCommit(id, {"uid"}));
    ASSERT_TRUE(registry.Commit(id, Record("out", "20240101T000000")));
    registry.SetLastChange(10);
    ASSERT_TRUE(restored.Load(index));
    EXPECT_EQ(10, restored.LastChange());
  }
}
