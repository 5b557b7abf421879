#pragma once
// The plugin's state, created once in OrthancPluginInitialize from the configuration: the
// Orthanc-backed store, the registry of results (an Orthanc global property), the automatic
// trigger, and job submission. REST handlers and the change callback reach it via GetPlugin().
#include "AutoTrigger.h"
#include "Configuration.h"
#include "JobOutcome.h"
#include "OrthancApi.h"
#include "OrthancStore.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"

#include <memory>
#include <string>

namespace disc
{
  class DiscPlugin
  {
  public:
    explicit DiscPlugin(Configuration config);

    const Configuration& GetConfiguration() const
    {
      return config_;
    }
    IDicomStore& GetStore()
    {
      return store_;
    }
    ResultRegistry& GetRegistry()
    {
      return registry_;
    }

    struct Submitted
    {
      std::string jobId;                     // Orthanc's job identifier
      std::shared_ptr<JobOutcome> outcome;   // ends when the job does
    };

    // Submits a RegistrationJob.
    Submitted Submit(const RegistrationRequest& request, bool automatic);

    void OnOrthancStarted();
    void OnOrthancStopped();
    void OnStableSeries(const std::string& seriesId);

  private:
    Configuration config_;
    OrthancStore store_;
    ResultRegistry registry_;
    AutoTrigger trigger_;
  };

  void CreatePlugin(Configuration config);
  void DestroyPlugin();
  DiscPlugin& GetPlugin();  // throws when not created

  // Orthanc's OnChange callback (registered in Plugin.cpp).
  OrthancPluginErrorCode OnChangeCallback(OrthancPluginChangeType changeType, OrthancPluginResourceType resourceType,
                                          const char* resourceId);
}
