#pragma once
// A physicist's decision on a registration: approved or rejected, a comment, who and when.
// Stored as JSON text in user-defined metadata 1024 of the REG instance (Orthanc keeps
// metadata 1024..65535 for its users, and deletes it with the instance), so that it lives
// and dies with the registration it judges. No Orthanc here: ReviewApi reads and writes it.
#include <json/value.h>

#include <string>

namespace disc
{
  constexpr int kDecisionMetadata = 1024;

  struct Decision
  {
    std::string decision;  // "approved" or "rejected"
    std::string comment;
    std::string user;      // the HTTP user; empty without authentication
    std::string time;      // UTC, ISO 8601
  };

  // {"Decision": "approved" | "rejected", "Comment": "..."}; a rejection needs a comment.
  // Throws Exception(BadRequest) naming what is wrong.
  Decision ParseDecisionRequest(const std::string& body);

  Json::Value DecisionToJson(const Decision& decision);

  // The stored text; throws Exception(Server) when it is not a decision.
  Decision DecisionFromJson(const Json::Value& stored);

  // The user name of an "Authorization: Basic ..." header value; empty for anything else.
  std::string UserFromAuthorization(const std::string& header);
}
