#pragma once
// Our thin C++ layer over Orthanc's C plugin SDK: the context, logging, owned SDK buffers and
// strings, and calls to Orthanc's built-in REST API. SDK failures throw
// Exception(Server).
#include "Exception.h"

#include <orthanc/OrthancCPlugin.h>

#include <json/value.h>

#include <string>

namespace disc
{
  void SetOrthancContext(OrthancPluginContext* context);
  OrthancPluginContext* GetOrthancContext();  // throws when not set

  void LogInfo(const std::string& message);
  void LogWarning(const std::string& message);
  void LogError(const std::string& message);

  // Owns an OrthancPluginMemoryBuffer filled by the SDK.
  class MemoryBuffer
  {
  public:
    MemoryBuffer();
    ~MemoryBuffer();
    MemoryBuffer(const MemoryBuffer&) = delete;
    MemoryBuffer& operator=(const MemoryBuffer&) = delete;

    OrthancPluginMemoryBuffer* operator*()
    {
      return &buffer_;
    }

    void Clear();
    std::string ToString() const;
    Json::Value ToJson() const;  // throws Exception(Server) when not JSON

  private:
    OrthancPluginMemoryBuffer buffer_;
  };

  // Owns a char* the SDK allocated (freed with OrthancPluginFreeString).
  class OrthancString
  {
  public:
    explicit OrthancString(char* text) :
      text_(text)
    {
    }
    ~OrthancString();
    OrthancString(const OrthancString&) = delete;
    OrthancString& operator=(const OrthancString&) = delete;

    bool IsNull() const
    {
      return text_ == nullptr;
    }
    std::string ToString() const
    {
      return text_ == nullptr ? std::string() : std::string(text_);
    }

  private:
    char* text_;
  };

  Json::Value ParseJson(const std::string& text);  // throws Exception(Server) when not JSON
  std::string WriteJson(const Json::Value& value, bool indented = true);

  // Built-in REST API of Orthanc. The *IfExists forms return false where Orthanc answers an
  // error (e.g. unknown resource); the others throw OrthancError naming the URI.
  bool RestGetIfExists(std::string& answer, const std::string& uri);
  bool RestGetJsonIfExists(Json::Value& answer, const std::string& uri);
  Json::Value RestGetJson(const std::string& uri);
  std::string RestGetBytes(const std::string& uri);
  Json::Value RestPostJson(const std::string& uri, const std::string& body);
  bool RestPutIfExists(const std::string& uri, const std::string& body);
  bool RestDelete(const std::string& uri);

  // A call with request headers that reports the HTTP status and the ETag of the answer
  // (OrthancPluginCallRestApi), for compare-and-swap on revisions (If-Match).
  struct RestAnswer
  {
    uint16_t status = 0;
    std::string body;
    std::string etag;  // empty when the answer has none
  };
  RestAnswer RestCall(OrthancPluginHttpMethod method, const std::string& uri, const std::string& body,
                      const std::string& ifMatch);
}
