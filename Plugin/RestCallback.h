#pragma once
// Every REST handler of the plugin goes through RestCallback<Handler>: exceptions never cross
// the C boundary; a disc::Exception is answered with HttpStatusOf its kind (400 for bad
// requests, 404 for unknown resources) and a JSON body {"HttpStatus", "Message"} naming the
// problem; anything else is HTTP 500 and a log line.
#include "Exception.h"
#include "HttpStatus.h"
#include "OrthancApi.h"

#include <json/value.h>

#include <string>
#include <vector>

namespace disc
{
  // The resource in the URI does not exist (404).
  struct RestRequest
  {
    OrthancPluginRestOutput* output;
    const OrthancPluginHttpRequest* http;

    std::string Group(uint32_t index) const;  // regex capture of the route
    std::string Body() const;
    std::string GetArgument(const std::string& key) const;  // "" when absent
  };

  void AnswerJson(OrthancPluginRestOutput* output, const Json::Value& value);
  void AnswerError(OrthancPluginRestOutput* output, uint16_t status, const std::string& message);

  using RestHandler = void (*)(const RestRequest& request);

  // `method` is the only HTTP method the route accepts.
  template <RestHandler Handler, OrthancPluginHttpMethod Method>
  OrthancPluginErrorCode RestCallback(OrthancPluginRestOutput* output, const char* /*url*/,
                                      const OrthancPluginHttpRequest* http)
  {
    try
    {
      if (http->method != Method)
      {
        OrthancPluginSendMethodNotAllowed(GetOrthancContext(), output, Method == OrthancPluginHttpMethod_Get ? "GET" : "POST");
        return OrthancPluginErrorCode_Success;
      }
      Handler(RestRequest{output, http});
    }
    catch (const Exception& e)
    {
      const uint16_t status = HttpStatusOf(e.GetKind());
      if (status >= 500)
      {
        LogError(e.what());
      }
      AnswerError(output, status, e.what());
    }
    catch (const std::exception& e)
    {
      LogError(std::string("REST handler failed: ") + e.what());
      AnswerError(output, 500, e.what());
    }
    catch (...)
    {
      return OrthancPluginErrorCode_Plugin;
    }
    return OrthancPluginErrorCode_Success;
  }
}
