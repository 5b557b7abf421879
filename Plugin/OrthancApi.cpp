#include "OrthancApi.h"

#include <json/reader.h>
#include <json/writer.h>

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

  bool RestDelete(const std::string& uri)
  {
    return OrthancPluginRestApiDelete(GetOrthancContext(), uri.c_str()) == OrthancPluginErrorCode_Success;
  }
}
