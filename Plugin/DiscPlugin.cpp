#include "DiscPlugin.h"

#include "RegistrationJob.h"
#include "ReviewApi.h"
#include "SeriesClassifier.h"
#include "StartupRecovery.h"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <set>
#include <thread>

namespace disc
{
  namespace
  {
    // Orthanc global property holding the registry's index (plugins use identifiers >= 1024).
    const int32_t kRegistryProperty = 5466;
    const std::chrono::seconds kRecoveryWait(60);
    const std::chrono::milliseconds kClaimsPeriod(1000);
    const int kChangesPage = 1000;
    const int kChangesPagesPerTick = 100;  // bounded work per tick; the next tick goes on
    const std::chrono::seconds kAnswerWait(5);  // for the synchronous requests to answer at a stop
    const std::chrono::seconds kForwardPoll(1);

    // An Orthanc job's State ("" when Orthanc does not know it) and its error text.
    std::string JobState(const std::string& jobId, std::string& error)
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
      // On PostgreSQL a write may lose a serialization conflict with another node's transaction
      // (Orthanc does not retry this one): try again; the next change saves it anyway.
      for (int attempt = 0; attempt < 5; attempt++)
      {
        if (OrthancPluginSetGlobalProperty(GetOrthancContext(), kRegistryProperty, serialized.c_str()) ==
            OrthancPluginErrorCode_Success)
        {
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20 * (attempt + 1)));  // under the registry lock: short
      }
      LogWarning("cannot save the index of registrations now; it is saved with the next change");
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
    forwards_(JobState,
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
    registry_.Configure(ClaimSettings{config_.nodeId, config_.leaseSeconds});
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
    std::string error;
    const std::string state = JobState(jobId, error);
    return state == "Pending" || state == "Running" || state == "Paused" || state == "Retry";
  }

  bool DiscPlugin::HasFailedJob(const std::string& jobId)
  {
    // A job Orthanc no longer knows was lost with a restart (the start-up resubmits its
    // registration); only one it lists as failed was cancelled before its first step.
    std::string error;
    return !jobId.empty() && JobState(jobId, error) == "Failure";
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
    if (!claimed.isNew && claimed.entry.IsLive() && claimed.entry.node == config_.nodeId &&
        !IsActiveJob(claimed.entry.jobId))
    {
      // Its job is gone without telling the registry (cancelled before it started): a new claim.
      registry_.Cancel(claimed.entry.id);
      claimed = registry_.ClaimRegistration(claim);
    }
    if (claimed.takenOver)
    {
      LogWarning("registration " + claimed.entry.id + ": the lease of its node ran out, taken over");
      RemoveJournaledOutputs(claimed.entry, store_);
      registry_.Requeue(claimed.entry.id);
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
      else  // nobody here waits on it: its job answers (on its node)
      {
        if (!claimed.entry.jobId.empty())  // empty: its node is submitting the job right now
        {
          existing.registration["ID"] = claimed.entry.jobId;
          existing.registration["Path"] = "/jobs/" + claimed.entry.jobId;
        }
        existing.registration["Entry"] = claimed.entry.id;
        existing.registration["Node"] = claimed.entry.node;
        existing.registration["State"] = ToString(claimed.entry.state);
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

  bool DiscPlugin::FollowChanges(std::vector<std::string>* newSeries)
  {
    int64_t last = registry_.LastChange();
    std::set<std::string> updated;
    std::vector<std::string> stable;
    bool reaches = true;
    for (int page = 0; page < kChangesPagesPerTick; page++)
    {
      const Json::Value changes =
        RestGetJson("/changes?since=" + std::to_string(last) + "&limit=" + std::to_string(kChangesPage));
      const Json::Value& list = changes["Changes"];
      if (page == 0 && last > 0 && (changes["Last"].asInt64() < last ||
                                    (!list.empty() && list[0]["Seq"].asInt64() > last + 1)))
      {
        reaches = false;  // the log was cleared (or shortened) since: it cannot say what happened
      }
      for (const Json::Value& change : list)
      {
        last = std::max(last, change["Seq"].asInt64());
        if (change["ResourceType"].asString() != "Series")
        {
          continue;
        }
        const std::string type = change["ChangeType"].asString();
        const std::string id = change["ID"].asString();
        if (type == "UpdatedMetadata")
        {
          updated.insert(id);
        }
        else if (type == "Deleted")
        {
          updated.erase(id);
          registry_.OnSeriesDeleted(id);
        }
        else if (type == "NewSeries" && newSeries != nullptr)
        {
          newSeries->push_back(id);
        }
        else if (type == "StableSeries" && newSeries == nullptr)
        {
          stable.push_back(id);
        }
      }
      if (changes["Done"].asBool() || list.empty())
      {
        break;
      }
    }
    for (const std::string& id : updated)
    {
      registry_.Refresh(id);  // another node's registrations (or ours, or an unrelated metadata)
    }
    for (const std::string& id : stable)
    {
      OfferStableSeries(id);
    }
    registry_.SaveChanges();
    registry_.SetLastChange(last);
    return reaches;
  }

  void DiscPlugin::OfferStableSeries(const std::string& seriesId)
  {
    {
      std::lock_guard<std::mutex> lock(stableMutex_);
      if (stableHere_.erase(seriesId) != 0)
      {
        return;  // this node received it: its change callback gave it to the trigger already
      }
    }
    // Received by another node (which may not run the plugin): offered to the automation here
    // too, the claim decides who runs it. Only CBCTs nobody registered yet, so that the other
    // nodes' series are not reported as skipped on every node.
    StoredSeries series;
    if (config_.automaticProcessing && !registry_.HasEntries(seriesId) && store_.LookupSeries(series, seriesId) &&
        IsCbct(series, config_.cbct))
    {
      trigger_.Enqueue(seriesId);
    }
  }

  void DiscPlugin::KeepClaims()
  {
    if (stopping_)
    {
      return;
    }
    try
    {
      FollowChanges(nullptr);
      const int64_t now = static_cast<int64_t>(std::time(nullptr));
      for (const RegistrationEntry& entry : registry_.OwnLive())
      {
        if (stopping_)
        {
          return;
        }
        if (HasFailedJob(entry.jobId))
        {
          // Orthanc ended the job without a step or a stop (cancelled while pending): the
          // registry must know, or a restart would run it again.
          LogWarning("registration " + entry.id + ": its job " + entry.jobId + " ended before it started; cancelled");
          registry_.Cancel(entry.id);
        }
        else if ((entry.leaseUntil - now) * 3 <= config_.leaseSeconds * 2 && !registry_.Renew(entry.id))
        {
          LogWarning("registration " + entry.id + ": the claim is no longer this node's; its job stops");
        }
      }
      for (const RegistrationEntry& expired : registry_.Expired())
      {
        if (expired.node != config_.nodeId)
        {
          TakeOver(expired);
        }
      }
    }
    catch (const std::exception& e)
    {
      LogError(std::string("keeping the claims failed: ") + e.what());
    }
  }

  void DiscPlugin::TakeOver(const RegistrationEntry& expired)
  {
    const std::optional<RegistrationEntry> taken = registry_.TakeOver(expired.id);
    if (!taken)
    {
      return;  // renewed by its node, or another node was faster
    }
    LogWarning("registration " + taken->id + " of CBCT " + taken->cbct + ": the lease of node " + expired.node +
               " ran out; this node takes it over");
    RemoveJournaledOutputs(*taken, store_);
    registry_.Requeue(taken->id);
    try
    {
      if (const std::optional<RegistrationEntry> requeued = registry_.Find(taken->id))
      {
        Resume(*requeued);
      }
    }
    catch (const std::exception& e)
    {
      registry_.Fail(taken->id, e.what());
      LogError("registration " + taken->id + " not resumed: " + e.what());
    }
  }

  void DiscPlugin::Recover()
  {
    try
    {
      OrthancString stored(OrthancPluginGetGlobalProperty(GetOrthancContext(), kRegistryProperty, ""));
      const bool loaded = !stored.ToString().empty() && registry_.Load(stored.ToString());
      if (!stored.ToString().empty() && !loaded)
      {
        LogWarning("the stored index of registrations is unreadable or of an older version; starting an empty one");
      }
      // Incremental when this node has read the log before and the log reaches back there;
      // else (first start, log cleared) every series is looked at once. With the automation on,
      // always every series: the log's position passes the CBCTs still waiting in the trigger
      // (StableAge) when Orthanc stops, and a start from it would never offer them again.
      std::vector<std::string> newSeries;
      const bool reaches = FollowChanges(&newSeries);
      const bool incremental = reaches && loaded && registry_.LastChange() > 0 && !config_.automaticProcessing;
      LogWarning("start-up: node " + config_.nodeId + ", " +
                 (incremental ? std::to_string(newSeries.size()) + " series new since the last start"
                              : std::string("looking at every series once")));
      const RecoveryReport report = RecoverAtStartup(registry_, store_, incremental ? &newSeries : nullptr);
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
    background_.SetPeriodic(kClaimsPeriod, [this] { KeepClaims(); });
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
    stopping_ = true;
    waits_.Stop(kAnswerWait);  // before Orthanc's HTTP server stops: its waiters answer now
    RegistrationJob::CancelAllForStop();  // before Orthanc closes its index under their uploads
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
      {
        std::lock_guard<std::mutex> lock(stableMutex_);
        stableHere_.insert(seriesId);
      }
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
