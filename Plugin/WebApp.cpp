#include "WebApp.h"

#include "WebAppResources.h"

#include <cstring>

namespace disc
{
  namespace
  {
    void Answer(const RestRequest& request, const char* body, const char* type)
    {
      OrthancPluginContext* context = GetOrthancContext();
      OrthancPluginSetHttpHeader(context, request.output, "Content-Security-Policy",
                                 "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
                                 "connect-src 'self'; form-action 'self'; frame-ancestors 'none'; base-uri 'none'");
      OrthancPluginSetHttpHeader(context, request.output, "X-Frame-Options", "DENY");
      OrthancPluginSetHttpHeader(context, request.output, "X-Content-Type-Options", "nosniff");
      OrthancPluginSetHttpHeader(context, request.output, "Referrer-Policy", "same-origin");
      OrthancPluginSetHttpHeader(context, request.output, "Cache-Control", "no-cache");
      OrthancPluginAnswerBuffer(context, request.output, body, std::strlen(body), type);
    }
  }

  void GetWebApp(const RestRequest& request)
  {
    Answer(request, WebAppPage(), "text/html; charset=utf-8");
  }

  void GetWebAppScript(const RestRequest& request)
  {
    Answer(request, WebAppScript(), "text/javascript; charset=utf-8");
  }

  void GetWebAppStyle(const RestRequest& request)
  {
    Answer(request, WebAppStyle(), "text/css; charset=utf-8");
  }

  const char* GetExplorerExtension()
  {
    return ExplorerExtension();
  }
}
