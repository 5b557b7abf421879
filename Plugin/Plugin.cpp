// Entry points of the OrthancDISC plugin: version check, configuration read once, routes.
#include "Configuration.h"
#include "DiscPlugin.h"
#include "OrthancApi.h"
#include "RestApi.h"
#include "RestCallback.h"
#include "ReviewApi.h"
#include "WebApp.h"

#include <string>

#include <unistd.h>

extern "C"
{
  ORTHANC_PLUGINS_API int32_t OrthancPluginInitialize(OrthancPluginContext* context)
  {
    disc::SetOrthancContext(context);
    if (OrthancPluginCheckVersion(context) == 0)
    {
      disc::LogError(std::string("this plugin needs Orthanc ") +
                     std::to_string(ORTHANC_PLUGINS_MINIMAL_MAJOR_NUMBER) + "." +
                     std::to_string(ORTHANC_PLUGINS_MINIMAL_MINOR_NUMBER) + "." +
                     std::to_string(ORTHANC_PLUGINS_MINIMAL_REVISION_NUMBER) + " or later, not " +
                     context->orthancVersion);
      return -1;
    }
    OrthancPluginSetDescription(context, "DISC: deformable CT to CBCT registration with CBCT intensity correction");

    try
    {
      disc::OrthancString text(OrthancPluginGetConfiguration(context));
      const Json::Value orthanc = disc::ParseJson(text.ToString());
      if (!orthanc.isMember("DISC"))
      {
        disc::LogWarning("no \"DISC\" section in the configuration: the plugin is disabled");
        return 0;
      }
      disc::Configuration config = disc::ParseConfiguration(orthanc["DISC"]);
      if (config.nodeId.empty())
      {
        char host[256] = {0};
        gethostname(host, sizeof(host) - 1);
        config.nodeId = disc::DefaultNodeId(host, orthanc.isMember("HttpPort") ? orthanc["HttpPort"].asInt() : 8042);
      }
      if (!config.enabled)
      {
        disc::LogWarning("DISC.Enable is false: the plugin is disabled");
        return 0;
      }
      disc::CreatePlugin(std::move(config));
    }
    catch (const std::exception& e)
    {
      disc::LogError(std::string("bad configuration: ") + e.what());
      return -1;  // Orthanc stops: a misconfigured server must not run silently
    }

    using disc::RestCallback;
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/register",
                                            RestCallback<disc::PostRegister, OrthancPluginHttpMethod_Post>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/registrations",
                                            RestCallback<disc::GetRegistrations, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/status",
                                            RestCallback<disc::GetStatus, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/series/([^/]+)/disc",
                                            RestCallback<disc::GetSeriesRegistrations, OrthancPluginHttpMethod_Get>);
    OrthancPluginRegisterRestCallbackNoLock(context, "/disc/app",
                                            RestCallback<disc::GetWebApp, OrthancPluginHttpMethod_Get>);
    disc::RegisterReviewRoutes(context);
    OrthancPluginExtendOrthancExplorer(context, disc::GetExplorerExtension());
    OrthancPluginRegisterOnChangeCallback(context, disc::OnChangeCallback);
    disc::LogWarning(std::string("version ") + DISC_PLUGIN_VERSION + " ready");
    return 0;
  }

  ORTHANC_PLUGINS_API void OrthancPluginFinalize()
  {
    disc::DestroyPlugin();
  }

  ORTHANC_PLUGINS_API const char* OrthancPluginGetName()
  {
    return "disc";
  }

  ORTHANC_PLUGINS_API const char* OrthancPluginGetVersion()
  {
    return DISC_PLUGIN_VERSION;
  }
}
