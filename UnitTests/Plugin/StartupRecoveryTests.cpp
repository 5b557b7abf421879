#include "StartupRecovery.h"

#include "FakeResultStore.h"
#include "OutputMark.h"

#include <gtest/gtest.h>

#include <json/writer.h>

#include <algorithm>

namespace disc
{
  namespace
  {
    std::string Mark(const std::string& entry, const std::string& state)
    {
      Json::StreamWriterBuilder builder;
      return Json::writeString(builder, OutputMark(entry, "key", "cbct", state));
    }

    class StartupRecoveryTest : public ::testing::Test
    {
    protected:
      StartupRecoveryTest() :
        registry_(&store_, nullptr)
      {
        store_.AddSeries("cbct", "1.2.cbct");
        store_.AddSeries("ct", "1.2.ct");
      }

      ResultRegistry::ClaimRequest Request(size_t instances)
      {
        ResultRegistry::ClaimRequest r;
        r.key = MakeRegistrationKey("ct", "cbct", "", Json::Value(Json::objectValue), instances);
        r.ct = "ct";
        r.cbct = "cbct";
        return r;
      }

      bool Deleted(const std::string& id) const
      {
        return std::find(store_.deleted.begin(), store_.deleted.end(), id) != store_.deleted.end();
      }

      FakeResultStore store_;
      ResultRegistry registry_;
    };
  }

  TEST_F(StartupRecoveryTest, TheJournalOfAnInterruptedCommitFindsItsDebrisAndTheEntryIsResubmitted)
  {
    const std::string id = registry_.ClaimRegistration(Request(7)).entry.id;
    ASSERT_TRUE(registry_.BeginCommit(id, {"uid-corrected", "uid-reg", "uid-rt"}));
    store_.AddSeries("corrected", "uid-corrected");  // marked pending
    store_.SetSeriesMetadata("corrected", kOutputMarkMetadata, Mark(id, "pending"));
    store_.AddSeries("reg", "uid-reg");  // killed before its mark was written

    const RecoveryReport report = RecoverAtStartup(registry_, store_);
    EXPECT_TRUE(Deleted("corrected"));
    EXPECT_TRUE(Deleted("reg"));
    EXPECT_FALSE(Deleted("cbct"));
    EXPECT_FALSE(Deleted("ct"));
    ASSERT_EQ(1u, report.toResubmit.size());
    EXPECT_EQ(id, report.toResubmit[0].id);
    EXPECT_EQ(EntryState::Queued, registry_.Find(id)->state);
    EXPECT_TRUE(registry_.Find(id)->outputUids.empty());
  }

  TEST_F(StartupRecoveryTest, AJournaledUidMarkedByAnotherEntryIsLeftAlone)
  {
    const std::string id = registry_.ClaimRegistration(Request(7)).entry.id;
    ASSERT_TRUE(registry_.BeginCommit(id, {"uid-x"}));
    store_.AddSeries("other", "uid-x");
    store_.SetSeriesMetadata("other", kOutputMarkMetadata, Mark("another-entry", "committed"));
    RecoverAtStartup(registry_, store_);
    EXPECT_TRUE(store_.Exists("other"));
  }

  TEST_F(StartupRecoveryTest, PendingMarksOfUncommittedEntriesAreDebrisAndOfCommittedOnesAreCompleted)
  {
    // An upload whose CBCT (and so its entry) was deleted mid-way: only the mark is left.
    store_.AddSeries("orphan", "uid-orphan");
    store_.SetSeriesMetadata("orphan", kOutputMarkMetadata, Mark("gone-entry", "pending"));

    // Killed between the registry's commit and the outputs' marks.
    const std::string id = registry_.ClaimRegistration(Request(7)).entry.id;
    ASSERT_TRUE(registry_.BeginCommit(id, {"uid-done"}));
    Json::Value record(Json::objectValue);
    record["CorrectedCBCT"] = "done";
    ASSERT_TRUE(registry_.Commit(id, record));
    store_.AddSeries("done", "uid-done");
    store_.SetSeriesMetadata("done", kOutputMarkMetadata, Mark(id, "pending"));

    // A committed output is never touched.
    store_.AddSeries("kept", "uid-kept");
    store_.SetSeriesMetadata("kept", kOutputMarkMetadata, Mark("gone-entry", "committed"));

    const RecoveryReport report = RecoverAtStartup(registry_, store_);
    EXPECT_TRUE(Deleted("orphan"));
    EXPECT_TRUE(store_.Exists("done"));
    EXPECT_NE(std::string::npos, store_.Metadata("done", kOutputMarkMetadata).find("committed"));
    EXPECT_EQ(std::vector<std::string>{"done"}, report.completedMarks);
    EXPECT_TRUE(store_.Exists("kept"));
    EXPECT_EQ(1u, registry_.Size());
  }

  TEST_F(StartupRecoveryTest, RegistrationsWhoseOutputsWentWhileStoppedAreForgotten)
  {
    const std::string id = registry_.ClaimRegistration(Request(7)).entry.id;
    ASSERT_TRUE(registry_.BeginCommit(id, {"uid"}));
    Json::Value record(Json::objectValue);
    record["CorrectedCBCT"] = "never-there";
    ASSERT_TRUE(registry_.Commit(id, record));
    const RecoveryReport report = RecoverAtStartup(registry_, store_);
    EXPECT_EQ(1u, report.forgottenRegistrations);
    EXPECT_EQ(0u, registry_.Size());
    EXPECT_EQ("", store_.Metadata("cbct", kCbctRegistrationsMetadata));
  }

  TEST_F(StartupRecoveryTest, SeriesWithoutEntriesOrMarkAreCandidates)
  {
    store_.AddSeries("output", "uid-output");
    store_.SetSeriesMetadata("output", kOutputMarkMetadata, Mark("e", "committed"));
    registry_.ClaimRegistration(Request(7));  // the CBCT has an entry
    const RecoveryReport report = RecoverAtStartup(registry_, store_);
    EXPECT_EQ(std::vector<std::string>{"ct"}, report.unregistered);
  }

  TEST_F(StartupRecoveryTest, OnlyTheSeriesNewSinceTheLastStartAreScanned)
  {
    store_.AddSeries("old-ct", "uid-old");
    store_.AddSeries("orphan", "uid-orphan");
    store_.SetSeriesMetadata("orphan", kOutputMarkMetadata, Mark("gone-entry", "pending"));
    const std::vector<std::string> newSeries{"ct", "deleted-meanwhile"};
    const RecoveryReport report = RecoverAtStartup(registry_, store_, &newSeries);
    EXPECT_EQ(std::vector<std::string>{"ct"}, report.unregistered);  // not old-ct
    EXPECT_TRUE(report.deletedSeries.empty());                      // the orphan is older
  }

  TEST_F(StartupRecoveryTest, ACandidateRegisteredByAnotherNodeIsNoCandidate)
  {
    ResultRegistry other(&store_, nullptr);
    other.Configure(ClaimSettings{"other-node", 60});
    const std::string theirs = other.ClaimRegistration(Request(7)).entry.id;  // unknown to registry_
    const std::vector<std::string> newSeries{"cbct"};
    const RecoveryReport report = RecoverAtStartup(registry_, store_, &newSeries);
    EXPECT_TRUE(report.unregistered.empty());
    EXPECT_TRUE(report.toResubmit.empty());  // live, but the other node's to run or to lose
    ASSERT_TRUE(registry_.Find(theirs));
    EXPECT_EQ("other-node", registry_.Find(theirs)->node);
  }
}
