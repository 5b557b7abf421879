#include "RestCallback.h"

namespace disc
{
  std::string RestRequest::Group(uint32_t index) const
  {
    if (index >= http->groupsCount)
    {
      throw std::out_of_range("route has no group " + std::to_string(index));
    }
    return http->groups[index];
  }

  std::string RestRequest::Body() const
  {
    return http->bodySize == 0 ? std::string()
                               : std::string(static_cast<const char*>(http->body), http->bodySize);
  }

  std::string RestRequest::GetArgument(const std::string& key) const
  {
    for (uint32_t i = 0; i < http->getCount; i++)
    {
      if (key == http->getKeys[i])
      {
        return http->getValues[i];
      }
    }
    return std::string();
  }

  void AnswerJson(OrthancPluginRestOutput* output, const Json::Value& value, uint16_t status)
  {
    const std::string text = WriteJson(value);
    if (status == 200)
    {
      OrthancPluginAnswerBuffer(GetOrthancContext(), output, text.data(), text.size(), "application/json");
      return;
    }
    OrthancPluginSetHttpHeader(GetOrthancContext(), output, "Content-Type", "application/json");
    OrthancPluginSendHttpStatus(GetOrthancContext(), output, status, text.data(), text.size());
  }

  void AnswerError(OrthancPluginRestOutput* output, uint16_t status, const std::string& message)
  {
    Json::Value body(Json::objectValue);
    body["HttpStatus"] = status;
    body["Message"] = message;
    const std::string text = WriteJson(body);
    OrthancPluginSetHttpHeader(GetOrthancContext(), output, "Content-Type", "application/json");
    OrthancPluginSendHttpStatus(GetOrthancContext(), output, status, text.data(), text.size());
  }
}
