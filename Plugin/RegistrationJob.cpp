#include "RegistrationJob.h"

#include "CaseMetricsJson.h"
#include "CaseSimilarity.h"
#include "CaseReading.h"
#include "CaseWriting.h"
#include "Exception.h"
#include "RegisterCase.h"
#include "ResultForwarder.h"
#include "ReviewApi.h"
#include "RunContext.h"

#include <chrono>
#include <set>

#ifndef DISC_PLUGIN_VERSION
#error DISC_PLUGIN_VERSION must be defined by the build
#endif

namespace disc
{
  namespace
  {
    const char* const kJobType = "DISC";

    using Clock = std::chrono::steady_clock;

    double SecondsSince(Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    // A counting semaphore limiting concurrent registrations, with counters for /disc/status.
    class JobSlots
    {
    public:
      void SetCapacity(int slots)
      {
        std::lock_guard<std::mutex> lock(mutex_);
        capacity_ = slots;
        freed_.notify_all();
      }

      // False when `cancel` was raised while waiting.
      bool Acquire(const std::atomic<bool>& cancel)
      {
        std::unique_lock<std::mutex> lock(mutex_);
        waiting_++;
        while (running_ >= capacity_ && !cancel.load())
        {
          freed_.wait_for(lock, std::chrono::milliseconds(100));
        }
        waiting_--;
        if (cancel.load())
        {
          return false;
        }
        running_++;
        return true;
      }

      void Release()
      {
        std::lock_guard<std::mutex> lock(mutex_);
        running_--;
        freed_.notify_one();
      }

      int Waiting()
      {
        std::lock_guard<std::mutex> lock(mutex_);
        return waiting_;
      }

      int Running()
      {
        std::lock_guard<std::mutex> lock(mutex_);
        return running_;
      }

    private:
      std::mutex mutex_;
      std::condition_variable freed_;
      int capacity_ = 1;
      int running_ = 0;
      int waiting_ = 0;
    };

    JobSlots slots_;

    // The jobs alive in this process, for CancelAllForStop.
    std::mutex liveMutex_;
    std::set<RegistrationJob*> live_;
    std::atomic<bool> orthancStopping_{false};

    class SlotGuard
    {
    public:
      ~SlotGuard()
      {
        slots_.Release();
      }
    };

    void LogToOrthanc(LogLevel level, const std::string& message)
    {
      if (level == LogLevel::Error)
      {
        LogError(message);
      }
      else if (level == LogLevel::Warning)
      {
        LogWarning(message);
      }
      else
      {
        LogInfo(message);
      }
    }

    // The job content's "Stage": what runs now, with the pyramid level and iteration of the DIR.
    std::string StageText(const Progress& p)
    {
      std::string text = Describe(p.stage);
      if (p.stage == Stage::Deformable)
      {
        text += " level " + std::to_string(p.level) + " iteration " + std::to_string(p.iteration);
      }
      return text;
    }

    struct DownloadedFiles
    {
      std::vector<std::string> ct;
      std::vector<std::string> cbct;
      std::optional<std::string> structureSet;
    };

    DownloadedFiles Download(const RegistrationRequest& request, const RunContext& context)
    {
      DownloadedFiles files;
      const size_t total = request.ct.instances.size() + request.cbct.instances.size() + 1;
      size_t done = 0;
      auto download = [&](const std::string& instanceId) {
        context.CheckCancel();
        context.Report(Stage::Download, static_cast<double>(done++) / total);
        return RestGetBytes("/instances/" + instanceId + "/file");
      };
      for (const std::string& id : request.ct.instances)
      {
        files.ct.push_back(download(id));
      }
      for (const std::string& id : request.cbct.instances)
      {
        files.cbct.push_back(download(id));
      }
      if (request.structureSet)
      {
        files.structureSet = download(request.structureSet->instanceId);
      }
      return files;
    }
  }

  RegistrationJob::RegistrationJob(RegistrationRequest request, RegistrationEntry entry, const Configuration& config,
                                   ResultRegistry& registry, IResultStore& store, AutomationEvents& events,
                                   ForwardFollower& forwards, bool automatic, std::shared_ptr<JobOutcome> outcome) :
    OrthancJob(kJobType),
    request_(std::move(request)),
    entry_(std::move(entry)),
    outputs_{config.outputs, config.regGridSpacingMm, DISC_PLUGIN_VERSION},
    forwardTo_(config.forwardTo),
    registry_(registry),
    store_(store),
    events_(events),
    forwards_(forwards),
    automatic_(automatic),
    outcome_(std::move(outcome))
  {
    UpdateContent(BaseContent());
    std::lock_guard<std::mutex> lock(liveMutex_);
    live_.insert(this);
  }

  RegistrationJob::~RegistrationJob()
  {
    {
      std::lock_guard<std::mutex> lock(liveMutex_);
      live_.erase(this);
    }
    cancel_ = true;
    JoinWorker();
    // Orthanc deletes a job that never ran at shutdown: its waiter must not wait for ever.
    outcome_->Fail(ErrorKind::Cancelled, "the job was removed before it finished");
  }

  void RegistrationJob::CancelAllForStop()
  {
    std::lock_guard<std::mutex> lock(liveMutex_);
    orthancStopping_ = true;
    for (RegistrationJob* job : live_)
    {
      job->cancel_ = true;
    }
  }

  void RegistrationJob::SetConcurrency(int slots)
  {
    slots_.SetCapacity(slots);
  }

  int RegistrationJob::WaitingCount()
  {
    return slots_.Waiting();
  }

  int RegistrationJob::RunningCount()
  {
    return slots_.Running();
  }

  Json::Value RegistrationJob::BaseContent() const
  {
    Json::Value content(Json::objectValue);
    content["CT"] = request_.ct.id;
    content["CBCT"] = request_.cbct.id;
    content["Patient"] = request_.cbct.patientId;
    content["PatientID"] = request_.cbct.dicomPatientId;
    content["SourceRTSTRUCT"] = request_.structureSet ? Json::Value(request_.structureSet->instanceId)
                                                      : Json::Value(Json::nullValue);
    content["Parameters"] = ParametersToJson(request_.parameters);
    content["Automatic"] = automatic_;
    content["Entry"] = entry_.id;
    content["Key"] = entry_.key.text;
    content["Node"] = entry_.node;
    return content;
  }

  OrthancPluginJobStepStatus RegistrationJob::Step()
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (state_ == State::Idle)
    {
      cancel_ = orthancStopping_.load();
      state_ = State::Running;
      worker_ = std::thread(&RegistrationJob::Work, this);
    }
    // Short steps keep cancellation responsive (Orthanc calls Stop only between steps).
    changed_.wait_for(lock, std::chrono::milliseconds(200), [this] { return state_ != State::Running; });
    if (state_ == State::Running && !registry_.IsOwnedHere(entry_.id))
    {
      lost_ = true;  // another node took the registration over (this node's lease ran out)
      cancel_ = true;
    }
    if (state_ == State::Uploaded)
    {
      JoinWorker();
      state_ = Commit() ? State::Succeeded : State::Failed;
    }
    switch (state_)
    {
      case State::Succeeded:
        return OrthancPluginJobStepStatus_Success;
      case State::Failed:
        return OrthancPluginJobStepStatus_Failure;
      default:
        return OrthancPluginJobStepStatus_Continue;
    }
  }

  void RegistrationJob::Stop(OrthancPluginJobStopReason reason)
  {
    if (reason == OrthancPluginJobStopReason_Paused || reason == OrthancPluginJobStopReason_Canceled)
    {
      cancel_ = true;
    }
    JoinWorker();
    if (reason != OrthancPluginJobStopReason_Paused && reason != OrthancPluginJobStopReason_Canceled)
    {
      return;  // success committed in Step; a failure discarded its upload in Work
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (state_ != State::Succeeded)
    {
      Discard();
      if (reason == OrthancPluginJobStopReason_Canceled)
      {
        registry_.Cancel(entry_.id);
      }
      else
      {
        registry_.Requeue(entry_.id);
      }
    }
    if (reason == OrthancPluginJobStopReason_Paused)
    {
      // A paused job starts over when resumed.
      state_ = State::Idle;
      UpdateProgress(0);
      UpdateContent(BaseContent());
    }
  }

  void RegistrationJob::Reset()
  {
    JoinWorker();
    std::lock_guard<std::mutex> lock(mutex_);
    registry_.Requeue(entry_.id);  // resubmitted after a failure or a cancel
    state_ = State::Idle;
    UpdateProgress(0);
    UpdateContent(BaseContent());
  }

  void RegistrationJob::JoinWorker()
  {
    if (worker_.joinable())
    {
      worker_.join();
    }
  }

  void RegistrationJob::Finish(State state)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    state_ = state;
    changed_.notify_all();
  }

  void RegistrationJob::Report(double fraction, const std::string& stage)
  {
    UpdateProgress(static_cast<float>(fraction));
    Json::Value content = BaseContent();
    content["Stage"] = stage;
    UpdateContent(content);
  }

  void RegistrationJob::Work()
  {
    try
    {
      content_ = Execute();
      Finish(State::Uploaded);
    }
    catch (const std::exception& e)
    {
      const Exception* typed = dynamic_cast<const Exception*>(&e);
      const ErrorKind kind = typed != nullptr ? typed->GetKind() : ErrorKind::Internal;
      Json::Value content = BaseContent();
      content["Error"] = e.what();
      content["ErrorKind"] = ToString(kind);
      UpdateContent(content);
      if (kind == ErrorKind::Cancelled && lost_)
      {
        Discard();  // the entry is the other node's now: nothing to write into it
        content["Error"] = "the registration was taken over by another node";
        UpdateContent(content);
      }
      else if (kind != ErrorKind::Cancelled)  // a cancel or pause is settled in Stop
      {
        Discard();
        registry_.Fail(entry_.id, e.what());
        LogError("registration of CBCT " + request_.cbct.id + " to CT " + request_.ct.id + " failed: " + e.what());
        if (automatic_)
        {
          events_.Record("failed", request_.cbct.id, "registration to CT " + request_.ct.id + " failed: " + e.what());
        }
      }
      outcome_->Fail(kind, e.what());
      Finish(State::Failed);
    }
  }

  Json::Value RegistrationJob::Execute()
  {
    Report(0, "waiting for a free registration slot");
    if (!slots_.Acquire(cancel_))
    {
      throw Exception(ErrorKind::Cancelled, "Cancelled");
    }
    SlotGuard slot;

    const Clock::time_point start = Clock::now();
    const ProgressPlan plan({Stage::Download, Stage::Decode, Stage::Rigid, Stage::Resample, Stage::Deformable,
                             Stage::Propagation, Stage::Encode, Stage::Upload});
    const RunContext context(LogToOrthanc, [&](const Progress& p) { Report(plan.Overall(p), StageText(p)); },
                             &cancel_);
    StageSeconds seconds;
    Clock::time_point step = Clock::now();
    const DownloadedFiles files = Download(request_, context);
    seconds.Add(Stage::Download, SecondsSince(step));

    context.Report(Stage::Decode, 0);
    step = Clock::now();
    const DicomCase input = ReadDicomCase(files.ct, files.cbct, files.structureSet);
    seconds.Add(Stage::Decode, SecondsSince(step));
    context.CheckCancel();

    CaseInput registration;
    registration.ct = &input.ct.image;
    registration.cbct = &input.cbct.image;
    registration.ctStructures = input.structureSet ? &input.structureSet->structures : nullptr;
    registration.params = request_.parameters;
    registration.outputs.warped = false;  // the outputs are the field and the corrected CBCT
    registration.outputs.maps = false;
    const CaseResult result = RegisterCase(registration, context);
    for (const auto& [stage, s] : result.seconds.entries)
    {
      seconds.Add(stage, s);
    }
    context.CheckCancel();
    step = Clock::now();
    const CaseSimilarity similarity = MeasureCaseSimilarity(input.ct.image, input.cbct.image, result);
    const double similaritySeconds = SecondsSince(step);
    context.CheckCancel();

    context.Report(Stage::Encode, 0);
    step = Clock::now();
    const DicomOutputs outputs =
      WriteDicomCase(input, files.cbct, result, request_.parameters.mode, outputs_);
    seconds.Add(Stage::Encode, SecondsSince(step));
    context.CheckCancel();

    context.Report(Stage::Upload, 0);
    step = Clock::now();
    if (!registry_.BeginCommit(entry_.id, OutputUids(outputs)))
    {
      throw Exception(ErrorKind::BadInput, "the registration of CBCT " + request_.cbct.id +
                      " is no longer this node's: the CBCT was deleted, or another node took it over");
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pending_.reset(new PendingUpload(store_, OutputMark(entry_.id, entry_.key.text, request_.cbct.id, "pending")));
    }
    stored_ = pending_->Store(outputs, cancel_);
    const UploadedResults& stored = stored_;
    seconds.Add(Stage::Upload, SecondsSince(step));

    Json::Value content = BaseContent();
    content["Registration"] = stored.registrationInstance;
    content["RegistrationSeries"] = stored.registrationSeries;
    content["CorrectedCBCT"] = stored.correctedSeries;
    content["RTSTRUCT"] = stored.structureSetInstance ? Json::Value(*stored.structureSetInstance) : Json::Value();
    content["RTSTRUCTSeries"] = stored.structureSetSeries ? Json::Value(*stored.structureSetSeries) : Json::Value();
    content["Metrics"] = CaseMetricsJson(result, registration.ctStructures);
    content["Metrics"]["CBCTSlices"] = static_cast<Json::UInt64>(input.cbct.info.sopInstanceUids.size());
    content["Metrics"]["CTSlices"] = static_cast<Json::UInt64>(input.ct.info.sopInstanceUids.size());
    content["Metrics"]["Similarity"] = SimilarityJson(similarity);
    content["Metrics"]["Similarity"]["Seconds"] = similaritySeconds;
    for (size_t n = 0; n < outputs.structureObservations.size(); n++)
    {
      const std::string& label = outputs.structureObservations[n].label;
      Json::Value& structure = content["Metrics"]["Structures"][static_cast<Json::ArrayIndex>(n)];
      structure["Observation"] = label;
      if (label != "PROPAGATED")
      {
        LogWarning("structure " + structure["Name"].asString() + " cut at the CBCT's field of view: " + label);
      }
    }
    content["Stages"] = StageSecondsJson(seconds);
    content["Device"] = result.registration.backend;
    content["Seconds"] = SecondsSince(start);
    context.CheckCancel();
    content["Stage"] = "done";
    return content;
  }

  bool RegistrationJob::Commit()
  {
    Json::Value record = content_;
    record["Time"] = UtcTimestamp();
    if (!registry_.Commit(entry_.id, record))
    {
      Discard();
      const std::string reason = "the registration of CBCT " + request_.cbct.id +
                                 " is no longer this node's: the CBCT was deleted, or another node took it over";
      Json::Value content = BaseContent();
      content["Error"] = reason;
      content["ErrorKind"] = ToString(ErrorKind::BadInput);
      UpdateContent(content);
      outcome_->Fail(ErrorKind::BadInput, reason);
      return false;
    }
    pending_->MarkCommitted();
    pending_.reset();
    if (!forwardTo_.empty())
    {
      Forward();
    }
    UpdateContent(content_);
    UpdateProgress(1);
    outcome_->Succeed(content_);
    WarmUpReview(content_["Registration"].asString());  // its first review then opens at once
    LogInfo("registered CBCT " + request_.cbct.id + " to CT " + request_.ct.id + " in " +
            std::to_string(content_["Seconds"].asDouble()) + " s on " + content_["Device"].asString());
    return true;
  }

  void RegistrationJob::Forward()
  {
    content_["Forward"] = SubmitForward(forwardTo_, stored_);
    if (content_["Forward"]["Submitted"].asBool())
    {
      LogInfo("results of CBCT " + request_.cbct.id + " sent to " + forwardTo_ + " by job " +
              content_["Forward"]["Job"].asString());
      forwards_.Follow(content_["Forward"]["Job"].asString(), request_.cbct.id, forwardTo_);  // a later failure
      return;
    }
    // The registration stands: the failure is the job's "Forward", a warning and an event.
    const std::string reason = "results of CBCT " + request_.cbct.id + " not forwarded to " + forwardTo_ + ": " +
                               content_["Forward"]["Error"].asString();
    LogWarning(reason);
    events_.Record("failed", request_.cbct.id, reason);
  }

  void RegistrationJob::Discard()
  {
    if (pending_)
    {
      pending_->Discard();
      pending_.reset();
    }
  }
}
