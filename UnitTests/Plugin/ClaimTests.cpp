// Claims of several nodes on one index: the pure rules (ClaimRules.h) and two registries (two
// nodes) sharing one store with revisions, a test clock, and a write slipped in between a read
// and the write that follows it.
#include "ClaimRules.h"
#include "ResultRegistry.h"

#include "FakeResultStore.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    const int kLease = 30;

    ResultRegistry::ClaimRequest Request(const std::string& cbct, size_t instances, bool automatic = false)
    {
      ResultRegistry::ClaimRequest r;
      r.key = MakeRegistrationKey("ct", cbct, "rt", Json::Value(Json::objectValue), instances);
      r.ct = "ct";
      r.cbct = cbct;
      r.automatic = automatic;
      return r;
    }

    RegistrationEntry Entry(const RegistrationKey& key, EntryState state, uint64_t sequence, int64_t leaseUntil)
    {
      RegistrationEntry e;
      e.key = key;
      e.state = state;
      e.sequence = sequence;
      e.leaseUntil = leaseUntil;
      e.node = "a";
      return e;
    }

    class TwoNodes : public ::testing::Test
    {
    protected:
      TwoNodes() :
        a_(&store_, nullptr),
        b_(&store_, nullptr)
      {
        store_.AddSeries("cbct", "1.2.cbct");
        a_.Configure(ClaimSettings{"node-a", kLease}, [this] { return now_; });
        b_.Configure(ClaimSettings{"node-b", kLease}, [this] { return now_; });
      }

      FakeResultStore store_;
      int64_t now_ = 1000000;
      ResultRegistry a_;
      ResultRegistry b_;
    };
  }

  TEST(ClaimRules, TheNewestEntryOfTheKeyAnswersWhileItsLeaseHolds)
  {
    const RegistrationKey key = MakeRegistrationKey("ct", "cbct", "", Json::Value(Json::objectValue), 7);
    const RegistrationKey other = MakeRegistrationKey("ct", "cbct", "", Json::Value(Json::objectValue), 8);
    EXPECT_EQ(ClaimAction::New, DecideClaim({}, key, false, false, 100).action);

    std::vector<RegistrationEntry> entries{Entry(other, EntryState::Queued, 1, 200),
                                           Entry(key, EntryState::Queued, 2, 200)};
    ClaimDecision d = DecideClaim(entries, key, false, false, 100);
    EXPECT_EQ(ClaimAction::Answer, d.action);
    EXPECT_EQ(1u, d.index);
    d = DecideClaim(entries, key, false, false, 200);  // the lease ran out: its node died
    EXPECT_EQ(ClaimAction::TakeOver, d.action);
    EXPECT_EQ(1u, d.index);
    EXPECT_TRUE(LeaseExpired(entries[1], 200));
    EXPECT_FALSE(LeaseExpired(entries[1], 199));
    EXPECT_EQ(ClaimAction::New, DecideClaim(entries, key, false, true, 100).action);  // Force

    // Done: a committed entry answers whatever its lease said; a failed one the automation only.
    entries[1].state = EntryState::Committed;
    EXPECT_EQ(ClaimAction::Answer, DecideClaim(entries, key, false, false, 500).action);
    EXPECT_FALSE(LeaseExpired(entries[1], 500));
    entries[1].state = EntryState::Failed;
    EXPECT_EQ(ClaimAction::Answer, DecideClaim(entries, key, true, false, 500).action);
    EXPECT_EQ(ClaimAction::New, DecideClaim(entries, key, false, false, 500).action);
  }

  TEST_F(TwoNodes, TheSecondNodeIsAnsweredByTheFirstNodesClaim)
  {
    const ResultRegistry::Claim first = a_.ClaimRegistration(Request("cbct", 7));
    ASSERT_TRUE(first.isNew);
    EXPECT_EQ("node-a", first.entry.node);
    EXPECT_EQ(now_ + kLease, first.entry.leaseUntil);

    // b has never seen the CBCT: the claim reads the store, not b's cache.
    const ResultRegistry::Claim second = b_.ClaimRegistration(Request("cbct", 7, true));
    EXPECT_FALSE(second.isNew);
    EXPECT_EQ(first.entry.id, second.entry.id);
    EXPECT_EQ("node-a", second.entry.node);
    EXPECT_TRUE(a_.IsOwnedHere(first.entry.id));
    EXPECT_FALSE(b_.IsOwnedHere(first.entry.id));
  }

  TEST_F(TwoNodes, OfTwoClaimsAtOnceOneWins)
  {
    // a claims between b's read and b's write: b's write conflicts, b re-reads and is answered.
    std::string winner;
    store_.beforeWrite = [&] { winner = a_.ClaimRegistration(Request("cbct", 7)).entry.id; };
    const ResultRegistry::Claim late = b_.ClaimRegistration(Request("cbct", 7));
    EXPECT_EQ(1, store_.conflicts);
    EXPECT_FALSE(late.isNew);
    EXPECT_EQ(winner, late.entry.id);

    // The first claim of a CBCT (its metadata absent) races the same way.
    store_.AddSeries("cbct2", "1.2.cbct2");
    store_.beforeWrite = [&] { winner = b_.ClaimRegistration(Request("cbct2", 7)).entry.id; };
    const ResultRegistry::Claim lateToo = a_.ClaimRegistration(Request("cbct2", 7));
    EXPECT_EQ(2, store_.conflicts);
    EXPECT_FALSE(lateToo.isNew);
    EXPECT_EQ(winner, lateToo.entry.id);
  }

  TEST_F(TwoNodes, ChangesOfOneNodeSurviveTheOtherNodesWrites)
  {
    const std::string running = a_.ClaimRegistration(Request("cbct", 7)).entry.id;
    const std::string grown = b_.ClaimRegistration(Request("cbct", 9)).entry.id;  // b never read a's entry
    ASSERT_TRUE(a_.BeginCommit(running, {"uid"}));  // a's cache lacks b's entry: the write keeps it
    b_.Refresh("cbct");
    ASSERT_TRUE(b_.Find(running));
    EXPECT_EQ(EntryState::Committing, b_.Find(running)->state);
    ASSERT_TRUE(b_.Find(grown));
    EXPECT_EQ(EntryState::Queued, b_.Find(grown)->state);
  }

  TEST_F(TwoNodes, AnExpiredClaimIsTakenOverAndItsFirstNodeCanNoLongerCommit)
  {
    const std::string id = a_.ClaimRegistration(Request("cbct", 7)).entry.id;
    ASSERT_TRUE(a_.BeginCommit(id, {"uid-of-a"}));
    b_.Refresh("cbct");
    EXPECT_TRUE(b_.Expired().empty());
    EXPECT_FALSE(b_.TakeOver(id));  // the lease holds

    now_ += kLease / 2;
    ASSERT_TRUE(a_.Renew(id));  // a renews while its job runs
    now_ += kLease / 2 + 1;
    // b's cache has not seen the renewal yet and takes the lease for expired; the take-over
    // reads the store and finds it renewed.
    EXPECT_EQ(1u, b_.Expired().size());
    EXPECT_FALSE(b_.TakeOver(id));
    EXPECT_TRUE(b_.Expired().empty());

    now_ += kLease;  // a died
    ASSERT_EQ(1u, b_.Expired().size());
    const std::optional<RegistrationEntry> taken = b_.TakeOver(id);
    ASSERT_TRUE(taken);
    EXPECT_EQ("node-b", taken->node);
    EXPECT_EQ(std::vector<std::string>{"uid-of-a"}, taken->outputUids);  // a's debris, for b to remove
    EXPECT_FALSE(a_.TakeOver(id));  // renewed by b's take-over

    // a was only slow: its lease is gone, and with it any change of the entry.
    EXPECT_FALSE(a_.Renew(id));
    EXPECT_FALSE(a_.IsOwnedHere(id));
    EXPECT_FALSE(a_.Commit(id, Json::Value(Json::objectValue)));
    a_.Fail(id, "a's job failed");
    b_.Requeue(id);
    ASSERT_TRUE(b_.BeginCommit(id, {"uid-of-b"}));
    ASSERT_TRUE(b_.Commit(id, Json::Value(Json::objectValue)));
    a_.Refresh("cbct");
    EXPECT_EQ(EntryState::Committed, a_.Find(id)->state);
    EXPECT_EQ("node-b", a_.Find(id)->node);
    EXPECT_EQ(1u, a_.Size());
  }

  TEST_F(TwoNodes, ARequestForAnExpiredClaimTakesItOver)
  {
    const std::string id = a_.ClaimRegistration(Request("cbct", 7)).entry.id;
    now_ += kLease;
    const ResultRegistry::Claim claim = b_.ClaimRegistration(Request("cbct", 7));
    EXPECT_TRUE(claim.isNew);
    EXPECT_TRUE(claim.takenOver);
    EXPECT_EQ(id, claim.entry.id);
    EXPECT_EQ("node-b", claim.entry.node);
    // Force replaces an expired claim instead of leaving it for a take-over.
    now_ += kLease;
    ResultRegistry::ClaimRequest forced = Request("cbct", 7);
    forced.force = true;
    const ResultRegistry::Claim replacing = a_.ClaimRegistration(forced);
    EXPECT_NE(id, replacing.entry.id);
    a_.Refresh("cbct");
    EXPECT_EQ(EntryState::Cancelled, a_.Find(id)->state);
    EXPECT_TRUE(a_.Expired().empty());
  }
}
