#include "DiscPlugin.h"

#include "RegistrationJob.h"

namespace disc
{
  namespace
  {
    // Orthanc global property holding the registry (plugins use identifiers >= 1024).
    const int32_t kRegistryProperty = 5466;

    std::unique_ptr<DiscPlugin> plugin_;

    void SaveRegistry(const std::string& serialized)
    {
      if (OrthancPluginSetGlobalProperty(GetOrthancContext(), kRegistryProperty, serialized.c_str()) !=
          OrthancPluginErrorCode_Success)
      {
        LogError("cannot save the list of registrations");
      }
    }
  }

  DiscPlugin::DiscPlugin(Configuration config) :
    config_(std::move(config)),
    registry_(SaveRegistry),
    trigger_(store_, config_, registry_,
             [this](const RegistrationRequest& request) { Submit(request, true); },
             [](const std::string& message) { LogInfo(message); })
  {
    RegistrationJob::SetConcurrency(config_.concurrentJobs);
  }

  DiscPlugin::Submitted DiscPlugin::Submit(const RegistrationRequest& request, bool automatic)
  {
    Submitted submitted;
    submitted.outcome = std::make_shared<JobOutcome>();
    std::unique_ptr<OrthancJob> job(
      new RegistrationJob(request, config_.outputs, registry_, automatic, submitted.outcome));
    submitted.jobId = OrthancJob::Submit(std::move(job), request.priority);
    LogInfo("job " + submitted.jobId + ": register CBCT " + request.cbct.id + " to CT " + request.ct.id);
    return submitted;
  }

  void DiscPlugin::OnOrthancStarted()
  {
    OrthancString stored(OrthancPluginGetGlobalProperty(GetOrthancContext(), kRegistryProperty, "[]"));
    if (!registry_.Load(stored.ToString()))
    {
      LogWarning("the stored list of registrations is unreadable; starting an empty one");
    }
    if (config_.automaticProcessing)
    {
      trigger_.Start();
    }
  }

  void DiscPlugin::OnOrthancStopped()
  {
    trigger_.Stop();
  }

  void DiscPlugin::OnStableSeries(const std::string& seriesId)
  {
    if (config_.automaticProcessing)
    {
      trigger_.Enqueue(seriesId);
    }
  }

  void CreatePlugin(Configuration config)
  {
    plugin_.reset(new DiscPlugin(std::move(config)));
  }

  void DestroyPlugin()
  {
    plugin_.reset();
  }

  DiscPlugin& GetPlugin()
  {
    if (!plugin_)
    {
      throw Exception(ErrorKind::Server, "The DISC plugin is not initialised");
    }
    return *plugin_;
  }

  OrthancPluginErrorCode OnChangeCallback(OrthancPluginChangeType changeType, OrthancPluginResourceType resourceType,
                                          const char* resourceId)
  {
    try
    {
      switch (changeType)
      {
        case OrthancPluginChangeType_OrthancStarted:
          GetPlugin().OnOrthancStarted();
          break;
        case OrthancPluginChangeType_OrthancStopped:
          GetPlugin().OnOrthancStopped();
          break;
        case OrthancPluginChangeType_StableSeries:
          if (resourceType == OrthancPluginResourceType_Series && resourceId != nullptr)
          {
            GetPlugin().OnStableSeries(resourceId);
          }
          break;
        default:
          break;
      }
      return OrthancPluginErrorCode_Success;
    }
    catch (const std::exception& e)
    {
      LogError(std::string("change callback failed: ") + e.what());
      return OrthancPluginErrorCode_Plugin;
    }
  }
}
