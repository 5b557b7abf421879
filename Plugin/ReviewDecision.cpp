#include "ReviewDecision.h"

#include "Exception.h"

#include <json/reader.h>

#include <memory>

namespace disc
{
  namespace
  {
    constexpr size_t kMaxComment = 4000;

    std::string DecodeBase64(const std::string& text)
    {
      static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
      std::string out;
      unsigned bits = 0;
      int count = 0;
      for (char c : text)
      {
        if (c == '=')
        {
          break;
        }
        const size_t value = alphabet.find(c);
        if (value == std::string::npos)
        {
          return "";  // not base64: no user
        }
        bits = (bits << 6) | static_cast<unsigned>(value);
        count += 6;
        if (count >= 8)
        {
          count -= 8;
          out.push_back(static_cast<char>((bits >> count) & 0xFF));
        }
      }
      return out;
    }
  }

  Decision ParseDecisionRequest(const std::string& body)
  {
    Json::Value json;
    std::string errors;
    Json::CharReaderBuilder builder;
    const std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
    if (!reader->parse(body.data(), body.data() + body.size(), &json, &errors) || !json.isObject())
    {
      throw Exception(ErrorKind::BadRequest, "The decision is not a JSON object");
    }
    Decision d;
    if (!json["Decision"].isString() ||
        (json["Decision"].asString() != "approved" && json["Decision"].asString() != "rejected"))
    {
      throw Exception(ErrorKind::BadRequest, "\"Decision\" must be \"approved\" or \"rejected\"");
    }
    d.decision = json["Decision"].asString();
    if (json.isMember("Comment") && !json["Comment"].isString())
    {
      throw Exception(ErrorKind::BadRequest, "\"Comment\" must be text");
    }
    d.comment = json["Comment"].asString();
    if (d.comment.size() > kMaxComment)
    {
      throw Exception(ErrorKind::BadRequest, "\"Comment\" is longer than " + std::to_string(kMaxComment) + " bytes");
    }
    if (d.decision == "rejected" && d.comment.find_first_not_of(" \t\r\n") == std::string::npos)
    {
      throw Exception(ErrorKind::BadRequest, "A rejection needs a \"Comment\" saying why");
    }
    return d;
  }

  Json::Value DecisionToJson(const Decision& d)
  {
    Json::Value json(Json::objectValue);
    json["Decision"] = d.decision;
    json["Comment"] = d.comment;
    json["User"] = d.user;
    json["Time"] = d.time;
    return json;
  }

  Decision DecisionFromJson(const Json::Value& stored)
  {
    if (!stored.isObject() || !stored["Decision"].isString())
    {
      throw Exception(ErrorKind::Server, "the stored decision is not readable");
    }
    return {stored["Decision"].asString(), stored["Comment"].asString(), stored["User"].asString(),
            stored["Time"].asString()};
  }

  std::string UserFromAuthorization(const std::string& header)
  {
    const std::string scheme = "Basic ";
    if (header.compare(0, scheme.size(), scheme) != 0)
    {
      return "";
    }
    const std::string credentials = DecodeBase64(header.substr(scheme.size()));
    const size_t colon = credentials.find(':');
    return colon == std::string::npos ? "" : credentials.substr(0, colon);  // never the password
  }
}
