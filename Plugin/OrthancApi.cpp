#include "OrthancApi.h"

#include <json/reader.h>
#include <json/writer.h>

#include <algorithm>
#include <cctype>
#include <memory>

namespace disc
{
  namespace
  {
    OrthancPluginContext* context_ = nullptr;

    std::string Describe(OrthancPluginErrorCode code)
    {
      const char* text = OrthancPluginGetErrorDescription(GetOrthancContext(), code);
      return text == nullptr ? "error " + std::to_string(static_cast<int>(code)) : std::string(text);
    }
  }

  void SetOrthancContext(OrthancPluginContext* context)
  {
    context_ = context;
  }

  OrthancPluginContext* GetOrthancContext()
  {
    if (context_ == nullptr)
    {
      throw Exception(ErrorKind::Server, "The Orthanc context is not set");
    }
    return context_;
  }

  void LogInfo(const std::string& message)
  {
    OrthancPluginLogInfo(GetOrthancContext(), ("DISC: " + message).c_str());
  }

  void LogWarning(const std::string& message)
  {
    OrthancPluginLogWarning(GetOrthancContext(), ("DISC: " + message).c_str());
  }

  void LogError(const std::string& message)
  {
    OrthancPluginLogError(GetOrthancContext(), ("DISC: " + message).c_str());
  }

  MemoryBuffer::MemoryBuffer()
  {
    buffer_.data = nullptr;
    buffer_.size = 0;
  }

  MemoryBuffer::~MemoryBuffer()
  {
    Clear();
  }

  void MemoryBuffer::Clear()
  {
    if (buffer_.data != nullptr)
    {
      OrthancPluginFreeMemoryBuffer(GetOrthancContext(), &buffer_);
      buffer_.data = nullptr;
      buffer_.size = 0;
    }
  }

  std::string MemoryBuffer::ToString() const
  {
    return buffer_.size == 0 ? std::string() : std::string(static_cast<const char*>(buffer_.data), buffer_.size);
  }

  Json::Value MemoryBuffer::ToJson() const
  {
    return ParseJson(ToString());
  }

  OrthancString::~OrthancString()
  {
    if (text_ != nullptr)
    {
      OrthancPluginFreeString(GetOrthancContext(), text_);
    }
  }

  Json::Value ParseJson(const std::string& text)
  {
    Json::CharReaderBuilder builder;
    std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
    Json::Value value;
    std::string errors;
    if (!reader->parse(text.data(), text.data() + text.size(), &value, &errors))
    {
      throw Exception(ErrorKind::Server, "Not JSON: " + errors);
    }
    return value;
  }

  std::string WriteJson(const Json::Value& value, bool indented)
  {
    Json::StreamWriterBuilder builder;
    builder["indentation"] = indented ? "  " : "";
    return Json::writeString(builder, value);
  }

  bool RestGetIfExists(std::string& answer, const std::string& uri)
  {
    MemoryBuffer buffer;
    if (OrthancPluginRestApiGet(GetOrthancContext(), *buffer, uri.c_str()) != OrthancPluginErrorCode_Success)
    {
      return false;
    }
    answer = buffer.ToString();
    return true;
  }

  bool RestGetJsonIfExists(Json::Value& answer, const std::string& uri)
  {
    std::string text;
    if (!RestGetIfExists(text, uri))
    {
      return false;
    }
    answer = ParseJson(text);
    return true;
  }

  std::string RestGetBytes(const std::string& uri)
  {
    MemoryBuffer buffer;
    const OrthancPluginErrorCode code = OrthancPluginRestApiGet(GetOrthancContext(), *buffer, uri.c_str());
    if (code != OrthancPluginErrorCode_Success)
    {
      throw Exception(ErrorKind::Server, "GET " + uri + " failed: " + Describe(code));
    }
    return buffer.ToString();
  }

  Json::Value RestGetJson(const std::string& uri)
  {
    return ParseJson(RestGetBytes(uri));
  }

  Json::Value RestPostJson(const std::string& uri, const std::string& body)
  {
    MemoryBuffer buffer;
    const OrthancPluginErrorCode code =
      OrthancPluginRestApiPost(GetOrthancContext(), *buffer, uri.c_str(), body.data(), body.size());
    if (code != OrthancPluginErrorCode_Success)
    {
      throw Exception(ErrorKind::Server, "POST " + uri + " failed: " + Describe(code));
    }
    return buffer.ToJson();
  }

  bool RestPutIfExists(const std::string& uri, const std::string& body)
  {
    MemoryBuffer buffer;
    return OrthancPluginRestApiPut(GetOrthancContext(), *buffer, uri.c_str(), body.data(), body.size()) ==
           OrthancPluginErrorCode_Success;
  }

  bool RestDelete(const std::string& uri)
  {
    return OrthancPluginRestApiDelete(GetOrthancContext(), uri.c_str()) == OrthancPluginErrorCode_Success;
  }

  RestAnswer RestCall(OrthancPluginHttpMethod method, const std::string& uri, const std::string& body,
                      const std::string& ifMatch)
  {
    MemoryBuffer answer;
    MemoryBuffer headers;
    const char* keys[] = {"If-Match"};
    const char* values[] = {ifMatch.c_str()};
    RestAnswer result;
    const OrthancPluginErrorCode code = OrthancPluginCallRestApi(
      GetOrthancContext(), *answer, *headers, &result.status, method, uri.c_str(), ifMatch.empty() ? 0 : 1, keys,
      values, body.data(), static_cast<uint32_t>(body.size()), 0);
    if (code == OrthancPluginErrorCode_Revision)
    {
      result.status = 409;
    }
    else if (code == OrthancPluginErrorCode_UnknownResource || code == OrthancPluginErrorCode_InexistentItem)
    {
      result.status = 404;
    }
    else if (code != OrthancPluginErrorCode_Success && result.status < 400)
    {
      throw Exception(ErrorKind::Server, "REST call " + uri + " failed: " + Describe(code));
    }
    result.body = answer.ToString();
    const std::string text = headers.ToString();
    if (!text.empty())
    {
      const Json::Value json = ParseJson(text);
      for (const std::string& name : json.getMemberNames())
      {
        std::string lower = name;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
        if (lower == "etag" && json[name].isString())
        {
          result.etag = json[name].asString();
        }
      }
    }
    return result;
  }
}
