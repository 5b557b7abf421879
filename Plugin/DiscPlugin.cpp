#include "DiscPlugin.h"

#include "RegistrationJob.h"
#include "ReviewApi.h"
#include "SeriesClassifier.h"
#include "StartupRecovery.h"

#include <chrono>

namespace disc
{
  namespace
  {
    // Orthanc global property holding the registry's index (plugins use identifiers >= 1024).
    const int32_t kRegistryProperty = 5466;
    const std::chrono::seconds kRecoveryWait(60);
    const std::chrono::seconds kAnswerWait(5);  // for the synchronous requests to answer at a stop
    const std::chrono::seconds kForwardPoll(1);

    std::string TransferState(const std::string& jobId, std::string& error)
    {
      Json::Value job;
      if (!RestGetJsonIfExists(job, "/jobs/" + jobId))
      {
        return std::string();
      }
      error = job["ErrorDescription"].asString();
      if (!job["ErrorDetails"].asString().empty())
      {
        error += " (" + job["ErrorDetails"].asString() + ")";
      }
      return job["State"].asString();
    }

    std::unique_ptr<DiscPlugin> plugin_;

    void SaveRegistryIndex(const std::string& serialized)
    {
      if (OrthancPluginSetGlobalProperty(GetOrthancContext(), kRegistryProperty, serialized.c_str()) !=
          OrthancPluginErrorCode_Success)
      {
        LogError("cannot save the index of registrations");
      }
    }

    // What the registry keeps to submit the registration again after a restart.
    Json::Value Resubmission(const RegistrationRequest& request, bool automatic)
    {
      Json::Value json(Json::objectValue);
      json["CT"] = request.ct.id;
      json["CBCT"] = request.cbct.id;
      json["RTSTRUCT"] = request.structureSet ? Json::Value(request.structureSet->instanceId) : Json::Value();
      json["Parameters"] = ParametersToJson(request.parameters);
      json["Priority"] = request.priority;
      json["Automatic"] = automatic;
      return json;
    }
  }

  DiscPlugin::DiscPlugin(Configuration config) :
    config_(std::move(config)),
    registry_(&store_, SaveRegistryIndex),
    forwards_(TransferState,
              [this](const std::string& cbct, const std::string& reason) {
                LogWarning(reason);
                events_.Record("failed", cbct, reason);
              },
              kForwardPoll),
    trigger_(store_, config_, registry_, events_,
             [this](const RegistrationRequest& request) { return Submit(request, true).isNew; },
             [](LogLevel level, const std::string& message) {
               if (level == LogLevel::Info)
               {
                 LogInfo(message);
               }
               else
               {
                 LogWarning(message);
               }
             })
  {
    RegistrationJob::SetConcurrency(config_.concurrentJobs);
  }

  DiscPlugin::~DiscPlugin()
  {
    if (stopper_.joinable())
    {
      stopper_.join();
    }
    background_.Stop();
    trigger_.Stop();
  }

  bool DiscPlugin::IsActiveJob(const std::string& jobId)
  {
    if (jobId.empty())
    {
      return true;  // claimed a moment ago, its job is being submitted
    }
    Json::Value job;
    if (!RestGetJsonIfExists(job, "/jobs/" + jobId))
    {
      return false;
    }
    const std::string state = job["State"].asString();
    return state == "Pending" || state == "Running" || state == "Paused" || state == "Retry";
  }

  void DiscPlugin::WaitUntilRecovered()
  {
    std::unique_lock<std::mutex> lock(recoveredMutex_);
    if (!recoveredChanged_.wait_for(lock, kRecoveryWait, [this] { return recovered_; }))
    {
      throw Exception(ErrorKind::Server, "the plugin is still recovering its registrations after the start; try again");
    }
  }

  DiscPlugin::Submitted DiscPlugin::Submit(const RegistrationRequest& request, bool automatic, bool force)
  {
    WaitUntilRecovered();
    return ClaimAndSubmit(request, automatic, force);
  }

  DiscPlugin::Submitted DiscPlugin::ClaimAndSubmit(const RegistrationRequest& request, bool automatic, bool force)
  {
    ResultRegistry::ClaimRequest claim;
    claim.key = KeyOfRequest(request);
    claim.ct = request.ct.id;
    claim.cbct = request.cbct.id;
    claim.patient = request.cbct.patientId;
    claim.patientId = request.cbct.dicomPatientId;
    claim.request = Resubmission(request, automatic);
    claim.automatic = automatic;
    claim.force = force;
    ResultRegistry::Claim claimed = registry_.ClaimRegistration(claim);
    if (!claimed.isNew && claimed.entry.IsLive() && !IsActiveJob(claimed.entry.jobId))
    {
      // Its job is gone without telling the registry (cancelled before it started): a new claim.
      registry_.Cancel(claimed.entry.id);
      claimed = registry_.ClaimRegistration(claim);
    }
    if (claimed.isNew)
    {
      return SubmitJob(request, claimed.entry, automatic);
    }

    Submitted existing;
    existing.isNew = false;
    existing.jobId = claimed.entry.jobId;
    if (claimed.entry.IsLive())
    {
      std::lock_guard<std::mutex> lock(outcomesMutex_);
      const auto found = outcomes_.find(claimed.entry.id);
      if (found != outcomes_.end())
      {
        existing.outcome = found->second;
      }
      else  // nobody here waits on it: its job answers
      {
        existing.registration["ID"] = claimed.entry.jobId;
        existing.registration["Path"] = "/jobs/" + claimed.entry.jobId;
      }
    }
    else
    {
      existing.registration = registry_.List("", claimed.entry.cbct);
      for (const Json::Value& record : existing.registration)
      {
        if (record["Entry"].asString() == claimed.entry.id)
        {
          existing.registration = record;
          break;
        }
      }
      if (!existing.registration.isObject())  // failed or cancelled: the entry itself says why
      {
        existing.registration = EntryToJson(claimed.entry);
      }
    }
    LogInfo("CBCT " + request.cbct.id + " to CT " + request.ct.id + ": answered by registration " +
            claimed.entry.id + " (" + ToString(claimed.entry.state) + ")");
    return existing;
  }

  DiscPlugin::Submitted DiscPlugin::SubmitJob(const RegistrationRequest& request, const RegistrationEntry& entry,
                                              bool automatic)
  {
    Submitted submitted;
    submitted.outcome = std::make_shared<JobOutcome>();
    std::unique_ptr<OrthancJob> job(new RegistrationJob(request, entry, config_, registry_, store_, events_, forwards_,
                                                        automatic, submitted.outcome));
    try
    {
      submitted.jobId = OrthancJob::Submit(std::move(job), request.priority);
    }
    catch (...)
    {
      registry_.Remove(entry.id);
      throw;
    }
    registry_.SetJob(entry.id, submitted.jobId);
    {
      std::lock_guard<std::mutex> lock(outcomesMutex_);
      outcomes_[entry.id] = submitted.outcome;
    }
    LogInfo("job " + submitted.jobId + ": register CBCT " + request.cbct.id + " to CT " + request.ct.id +
            " (registration " + entry.id + ")");
    return submitted;
  }

  void DiscPlugin::Resume(const RegistrationEntry& entry)
  {
    const Json::Value& saved = entry.request;
    RegistrationRequest request;
    StoredStructureSet structureSet;
    if (!store_.LookupSeries(request.ct, saved["CT"].asString()) ||
        !store_.LookupSeries(request.cbct, saved["CBCT"].asString()) ||
        (saved["RTSTRUCT"].isString() && !store_.LookupStructureSet(structureSet, saved["RTSTRUCT"].asString())))
    {
      registry_.Fail(entry.id, "an input of the registration is gone");
      LogWarning("registration " + entry.id + " not resumed: an input is gone");
      return;
    }
    if (saved["RTSTRUCT"].isString())
    {
      request.structureSet = structureSet;
    }
    request.parameters = config_.parameters;
    ApplyParametersJson(request.parameters, saved["Parameters"], "Parameters", true);
    request.priority = saved["Priority"].asInt();
    const bool automatic = saved["Automatic"].asBool();
    if (KeyOfRequest(request) == entry.key)
    {
      SubmitJob(request, entry, automatic);
    }
    else
    {
      registry_.Remove(entry.id);  // the CBCT changed meanwhile: a registration of what it is now
      ClaimAndSubmit(request, automatic, false);
    }
  }

  void DiscPlugin::Recover()
  {
    try
    {
      OrthancString stored(OrthancPluginGetGlobalProperty(GetOrthancContext(), kRegistryProperty, ""));
      if (!stored.ToString().empty() && !registry_.Load(stored.ToString()))
      {
        LogWarning("the stored index of registrations is unreadable or of an older version; starting an empty one");
      }
      const RecoveryReport report = RecoverAtStartup(registry_, store_);
      LogWarning("start-up: " + std::to_string(report.deletedSeries.size()) + " partial output series removed, " +
                 std::to_string(report.completedMarks.size()) + " commits completed, " +
                 std::to_string(report.forgottenRegistrations) + " registrations with deleted outputs forgotten, " +
                 std::to_string(report.toResubmit.size()) + " interrupted registrations resubmitted");
      for (const RegistrationEntry& entry : report.toResubmit)
      {
        try
        {
          Resume(entry);
        }
        catch (const std::exception& e)
        {
          registry_.Fail(entry.id, e.what());
          LogError("registration " + entry.id + " not resumed: " + e.what());
        }
      }
      MarkRecovered();  // the scan below only feeds the automation, which has not started
      if (config_.automaticProcessing)
      {
        const OutputPredicate recorded = [this](const StoredSeries& s) { return registry_.IsOutput(s); };
        for (const std::string& id : report.unregistered)
        {
          StoredSeries series;
          if (store_.LookupSeries(series, id) && IsCbct(series, config_.cbct) && !IsOwnOutput(series, recorded))
          {
            LogInfo("start-up: CBCT " + id + " was never registered");
            trigger_.Enqueue(id);
          }
        }
      }
    }
    catch (const std::exception& e)
    {
      LogError(std::string("start-up recovery failed: ") + e.what());
    }
    MarkRecovered();
    if (config_.automaticProcessing)
    {
      trigger_.Start();
    }
  }

  void DiscPlugin::MarkRecovered()
  {
    {
      // From here on requests may claim: the registry is loaded, clean and its work resubmitted.
      std::lock_guard<std::mutex> lock(recoveredMutex_);
      recovered_ = true;
    }
    recoveredChanged_.notify_all();
  }

  void DiscPlugin::OnOrthancStarted()
  {
    background_.Start();
    background_.Post([this] { Recover(); });
  }

  void DiscPlugin::OnOrthancStopped()
  {
    waits_.Stop(kAnswerWait);  // before Orthanc's HTTP server stops: its waiters answer now
    forwards_.Stop();
    // Joined elsewhere: Orthanc holds its change-callback lock while it calls us, and submitting
    // a job takes that lock (JobSubmitted is signalled on the submitting thread), so joining the
    // trigger or the recovery here, while one submits a job, would never return.
    stopper_ = std::thread([this] {
      StopReviewWarmUp();
      background_.Stop();
      trigger_.Stop();
    });
  }

  void DiscPlugin::OnStableSeries(const std::string& seriesId)
  {
    if (config_.automaticProcessing)
    {
      trigger_.Enqueue(seriesId);
    }
  }

  void DiscPlugin::OnSeriesDeleted(const std::string& seriesId)
  {
    if (registry_.OnSeriesDeleted(seriesId))
    {
      background_.Post([this] { SaveRegistryChanges(); });
    }
  }

  void DiscPlugin::SaveRegistryChanges()
  {
    try
    {
      registry_.SaveChanges();
    }
    catch (const std::exception& e)
    {
      LogError(std::string("cannot save the registrations: ") + e.what());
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
        case OrthancPluginChangeType_Deleted:
          if (resourceType == OrthancPluginResourceType_Series && resourceId != nullptr)
          {
            GetPlugin().OnSeriesDeleted(resourceId);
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
