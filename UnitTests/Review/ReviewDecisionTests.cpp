// A decision's request, stored form and user.
#include "Exception.h"
#include "ReviewDecision.h"

#include <gtest/gtest.h>

namespace disc
{
  TEST(ParseDecisionRequest, TakesApprovalsAndRejectionsWithAComment)
  {
    const Decision approved = ParseDecisionRequest(R"({"Decision": "approved"})");
    EXPECT_EQ(approved.decision, "approved");
    EXPECT_EQ(approved.comment, "");
    const Decision rejected = ParseDecisionRequest(R"({"Decision": "rejected", "Comment": "folds <here>"})");
    EXPECT_EQ(rejected.comment, "folds <here>");
  }

  TEST(ParseDecisionRequest, RefusesWhatIsNotADecision)
  {
    EXPECT_THROW(ParseDecisionRequest("{not json"), Exception);
    EXPECT_THROW(ParseDecisionRequest(R"({"Decision": "maybe"})"), Exception);
    EXPECT_THROW(ParseDecisionRequest(R"({"Decision": "approved", "Comment": 3})"), Exception);
    EXPECT_THROW(ParseDecisionRequest(R"({"Decision": "rejected", "Comment": "  "})"), Exception);
    EXPECT_THROW(ParseDecisionRequest(R"({"Decision": "approved", "Comment": ")" + std::string(5000, 'x') + "\"}"),
                 Exception);
  }

  TEST(DecisionJson, RoundTrips)
  {
    const Decision d{"rejected", "why", "alice", "2026-01-02T03:04:05Z"};
    const Decision back = DecisionFromJson(DecisionToJson(d));
    EXPECT_EQ(back.decision, d.decision);
    EXPECT_EQ(back.comment, d.comment);
    EXPECT_EQ(back.user, d.user);
    EXPECT_EQ(back.time, d.time);
    EXPECT_THROW(DecisionFromJson(Json::Value("text")), Exception);
  }

  TEST(UserFromAuthorization, ReadsTheBasicUserAndNeverThePassword)
  {
    EXPECT_EQ(UserFromAuthorization("Basic YWxpY2U6c2VjcmV0"), "alice");  // alice:secret
    EXPECT_EQ(UserFromAuthorization("Basic b3JhbmM6"), "oranc");          // oranc: (empty password)
    EXPECT_EQ(UserFromAuthorization("Bearer abc"), "");
    EXPECT_EQ(UserFromAuthorization(""), "");
    EXPECT_EQ(UserFromAuthorization("Basic !!!"), "");
    EXPECT_EQ(UserFromAuthorization("Basic bm9jb2xvbg=="), "");  // "nocolon": not user:password
  }
}
