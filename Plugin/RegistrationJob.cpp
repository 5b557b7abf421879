#include "RegistrationJob.h"

#include "Exception.h"
#include "RegistrationTask.h"
#include "ResultForwarder.h"
#include "ResultUploader.h"

#include <chrono>

namespace disc
{
  namespace
  {
    const char* const kJobType = "DISC";

    // Shares of the job's progress.
    const double kDownloadShare = 0.08;
    const double kUploadShare = 0.07;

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

    class SlotGuard
    {
    public:
      ~SlotGuard()
      {
        slots_.Release();
      }
    };

    const char* KindName(ErrorKind kind)
    {
      switch (kind)
      {
        case ErrorKind::BadInput:
          return "BadInput";
        case ErrorKind::BadParameter:
          return "BadParameter";
        case ErrorKind::Device:
          return "Device";
        case ErrorKind::Cancelled:
          return "Cancelled";
        default:
          return "Internal";
      }
    }

    void CheckCancel(const std::atomic<bool>& cancel)
    {
      if (cancel.load())
      {
        throw Exception(ErrorKind::Cancelled, "Cancelled");
      }
    }
  }

  RegistrationJob::RegistrationJob(RegistrationRequest request, const Configuration& config, ResultRegistry& registry,
                                   AutomationEvents& events, bool automatic) :
    OrthancJob(kJobType),
    request_(std::move(request)),
    descriptions_(config.outputs),
    regGridSpacingMm_(config.regGridSpacingMm),
    forwardTo_(config.forwardTo),
    registry_(registry),
    events_(events),
    automatic_(automatic)
  {
    UpdateContent(BaseContent());
  }

  RegistrationJob::~RegistrationJob()
  {
    cancel_ = true;
    JoinWorker();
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
    return content;
  }

  OrthancPluginJobStepStatus RegistrationJob::Step()
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (state_ == State::Idle)
    {
      cancel_ = false;
      state_ = State::Running;
      worker_ = std::thread(&RegistrationJob::Work, this);
    }
    // Short steps keep cancellation responsive (Orthanc calls Stop only between steps).
    changed_.wait_for(lock, std::chrono::milliseconds(200), [this] { return state_ != State::Running; });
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
    if (reason == OrthancPluginJobStopReason_Paused)
    {
      // A paused job starts over when resumed.
      std::lock_guard<std::mutex> lock(mutex_);
      state_ = State::Idle;
      UpdateProgress(0);
      UpdateContent(BaseContent());
    }
  }

  void RegistrationJob::Reset()
  {
    JoinWorker();
    std::lock_guard<std::mutex> lock(mutex_);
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
      Execute();
      Finish(State::Succeeded);
    }
    catch (const std::exception& e)
    {
      Json::Value content = BaseContent();
      const Exception* engine = dynamic_cast<const Exception*>(&e);
      content["Error"] = e.what();
      content["ErrorKind"] = engine != nullptr ? KindName(engine->GetKind())
                                               : dynamic_cast<const OrthancError*>(&e) != nullptr ? "Orthanc" : "Internal";
      UpdateContent(content);
      if (engine == nullptr || engine->GetKind() != ErrorKind::Cancelled)
      {
        LogError("registration of CBCT " + request_.cbct.id + " to CT " + request_.ct.id + " failed: " + e.what());
        if (automatic_)
        {
          events_.Record("failed", request_.cbct.id, "registration to CT " + request_.ct.id + " failed: " + e.what());
        }
      }
      Finish(State::Failed);
    }
  }

  void RegistrationJob::Execute()
  {
    Report(0, "waiting for a free registration slot");
    if (!slots_.Acquire(cancel_))
    {
      throw Exception(ErrorKind::Cancelled, "Cancelled");
    }
    SlotGuard slot;

    RegistrationTaskInput input;
    input.parameters = request_.parameters;
    input.descriptions = descriptions_;
    input.regGridSpacingMm = regGridSpacingMm_;
    const size_t total = request_.ct.instances.size() + request_.cbct.instances.size() + 1;
    size_t done = 0;
    auto download = [&](const std::string& instanceId)
    {
      CheckCancel(cancel_);
      Report(kDownloadShare * static_cast<double>(done++) / total, "downloading the series");
      return RestGetBytes("/instances/" + instanceId + "/file");
    };
    for (const std::string& id : request_.ct.instances)
    {
      input.ctFiles.push_back(download(id));
    }
    for (const std::string& id : request_.cbct.instances)
    {
      input.cbctFiles.push_back(download(id));
    }
    if (request_.structureSet)
    {
      input.structureSetFile = download(request_.structureSet->instanceId);
    }

    const auto log = [](LogLevel level, const std::string& message)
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
    };
    const auto progress = [this](double fraction, const std::string& stage)
    {
      Report(kDownloadShare + (1 - kDownloadShare - kUploadShare) * fraction, stage);
    };
    const RegistrationTaskOutput output = RunRegistrationTask(input, progress, &cancel_, log);
    CheckCancel(cancel_);

    Report(1 - kUploadShare, "storing the results");
    registry_.AnnounceOutputSeries(output.correctedSeriesUid);
    const UploadedResults stored = UploadResults(output);

    Json::Value content = BaseContent();
    content["Registration"] = stored.registrationInstance;
    content["RegistrationSeries"] = stored.registrationSeries;
    content["CorrectedCBCT"] = stored.correctedSeries;
    content["RTSTRUCT"] = stored.structureSetInstance ? Json::Value(*stored.structureSetInstance) : Json::Value();
    content["RTSTRUCTSeries"] = stored.structureSetSeries ? Json::Value(*stored.structureSetSeries) : Json::Value();
    content["Metrics"] = output.metrics;
    content["Device"] = output.device;
    content["Seconds"] = output.seconds;
    if (!forwardTo_.empty())
    {
      Report(1 - kUploadShare / 2, "forwarding the results to " + forwardTo_);
      content["Forward"] = ForwardResults(forwardTo_, stored, cancel_);
      if (!content["Forward"]["Success"].asBool())
      {
        const std::string reason = "results of CBCT " + request_.cbct.id + " not forwarded to " + forwardTo_ + ": " +
                                   content["Forward"]["Error"].asString();
        LogWarning(reason);
        events_.Record("failed", request_.cbct.id, reason);
      }
    }
    content["Stage"] = "done";

    Json::Value record = content;
    record["Time"] = UtcTimestamp();
    registry_.Add(record);

    UpdateContent(content);
    UpdateProgress(1);
    LogInfo("registered CBCT " + request_.cbct.id + " to CT " + request_.ct.id + " in " +
            std::to_string(output.seconds) + " s on " + output.device);
  }
}
