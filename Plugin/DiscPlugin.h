#pragma once
// The plugin's state, created once in OrthancPluginInitialize from the configuration: the
// Orthanc-backed store, the registry of registrations (metadata of the CBCTs, ResultRegistry.h),
// the automatic trigger, and job submission, exactly once per content key. REST handlers and
// the change callback reach it via GetPlugin().
//
// At start-up (OrthancStarted) a background thread loads the registry, reads Orthanc's change
// log since this node last did, removes the debris of interrupted commits, resubmits this
// node's registrations that were queued or running when Orthanc stopped (the durable queue is
// the registry itself) and hands the CBCTs that were stored but never registered to the
// automatic trigger; the trigger starts after it.
//
// Several nodes on one index: then, every second, the same thread follows the change log (the
// registrations other nodes write, deletions, CBCTs other nodes received), renews the leases of this node's registrations
// (and cancels those whose Orthanc job ended without a word: cancelled while still pending),
// and takes over the registrations whose node's lease ran out. A single node runs the same.
#include "AutoTrigger.h"
#include "BackgroundTasks.h"
#include "Configuration.h"
#include "ForwardFollower.h"
#include "JobOutcome.h"
#include "OrthancApi.h"
#include "OrthancStore.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"
#include "SynchronousWaits.h"

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <atomic>
#include <thread>

namespace disc
{
  class DiscPlugin
  {
  public:
    explicit DiscPlugin(Configuration config);
    ~DiscPlugin();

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
    const AutomationEvents& GetEvents() const
    {
      return events_;
    }
    SynchronousWaits& GetSynchronousWaits()
    {
      return waits_;
    }

    struct Submitted
    {
      std::string jobId;                    // Orthanc's job identifier (of the running job when not new)
      std::shared_ptr<JobOutcome> outcome;  // ends when the job does; null for a committed registration
      bool isNew = true;                    // false: an earlier request of the same content answers
      Json::Value registration;             // when not new and committed: its record
    };

    // Claims the request's content key and submits a RegistrationJob, unless a registration of
    // the same content exists or runs (see ResultRegistry::ClaimRegistration) and not `force`.
    // Waits (bounded) for the start-up recovery: claims need the loaded registry. Throws
    // Exception(Server) when it is still running.
    Submitted Submit(const RegistrationRequest& request, bool automatic, bool force = false);

    void OnOrthancStarted();
    void OnOrthancStopped();
    void OnStableSeries(const std::string& seriesId);
    void OnSeriesDeleted(const std::string& seriesId);

  private:
    Submitted ClaimAndSubmit(const RegistrationRequest& request, bool automatic, bool force);
    Submitted SubmitJob(const RegistrationRequest& request, const RegistrationEntry& entry, bool automatic);
    bool IsActiveJob(const std::string& jobId);
    void Recover();
    void Resume(const RegistrationEntry& entry);
    // Reads the change log since the registry's last change; `newSeries` (when not null)
    // receives the series created meanwhile. False when the log no longer reaches back there.
    bool FollowChanges(std::vector<std::string>* newSeries);
    void OfferStableSeries(const std::string& seriesId);
    void KeepClaims();
    static bool HasFailedJob(const std::string& jobId);
    void TakeOver(const RegistrationEntry& expired);
    void SaveRegistryChanges();
    void WaitUntilRecovered();
    void MarkRecovered();

    Configuration config_;
    OrthancStore store_;
    ResultRegistry registry_;
    AutomationEvents events_;
    ForwardFollower forwards_;  // the transfers to "ForwardTo", until they end
    AutoTrigger trigger_;
    BackgroundTasks background_;  // start-up recovery, then saves after deletions
    std::mutex recoveredMutex_;
    std::condition_variable recoveredChanged_;
    bool recovered_ = false;
    std::mutex stableMutex_;
    std::set<std::string> stableHere_;  // StableSeries this node's callback saw, until the change log shows them
    std::mutex outcomesMutex_;
    std::map<std::string, std::shared_ptr<JobOutcome>> outcomes_;  // by entry, for repeated synchronous requests
    SynchronousWaits waits_;
    std::thread stopper_;  // stops the trigger and the recovery once Orthanc stops (OnOrthancStopped)
    // Raised when Orthanc stops: its jobs end then without a word to the registry, and the claims'
    // upkeep must not take that for a cancel (the next start resubmits them).
    std::atomic<bool> stopping_{false};
  };

  void CreatePlugin(Configuration config);
  void DestroyPlugin();
  DiscPlugin& GetPlugin();  // throws when not created

  // Orthanc's OnChange callback (registered in Plugin.cpp).
  OrthancPluginErrorCode OnChangeCallback(OrthancPluginChangeType changeType, OrthancPluginResourceType resourceType,
                                          const char* resourceId);
}
