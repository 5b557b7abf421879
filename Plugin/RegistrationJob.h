#pragma once
// One CT -> CBCT registration as an Orthanc job ("DISC" in /jobs). The work runs on a thread of
// its own so that Step returns within a fraction of a second: Orthanc only delivers a cancel or
// pause (through Stop) between steps, and Stop raises the engine's cancel flag, which the
// rigid and deformable stages check every iteration.
//
// The data path, top to bottom in Execute: download the series -> ReadDicomCase ->
// RegisterCase -> WriteDicomCase -> UploadResults. Progress follows the stages (RunContext);
// content while running: CT, CBCT, Parameters, Stage; on success the results, the metrics and
// the seconds of each stage ("Stages"); on failure "Error" (the reason) and "ErrorKind".
#include "Configuration.h"
#include "JobOutcome.h"
#include "OrthancJob.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"

#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

namespace disc
{
  class RegistrationJob : public OrthancJob
  {
  public:
    // `outcome` receives the job's end (success or failure) for a synchronous request.
    RegistrationJob(RegistrationRequest request, const OutputDescriptions& descriptions,
                    ResultRegistry& registry, bool automatic, std::shared_ptr<JobOutcome> outcome);
    ~RegistrationJob() override;

    // How many registrations run at once; more jobs wait (cancellable) for a slot.
    static void SetConcurrency(int slots);
    // Jobs of this plugin that are waiting for a slot / running.
    static int WaitingCount();
    static int RunningCount();

  protected:
    OrthancPluginJobStepStatus Step() override;
    void Stop(OrthancPluginJobStopReason reason) override;
    void Reset() override;

  private:
    enum class State
    {
      Idle,
      Running,
      Succeeded,
      Failed
    };

    void Work();
    Json::Value Execute();
    void Finish(State state);
    void Report(double fraction, const std::string& stage);
    void JoinWorker();
    Json::Value BaseContent() const;

    const RegistrationRequest request_;
    const OutputDescriptions descriptions_;
    ResultRegistry& registry_;
    const bool automatic_;
    const std::shared_ptr<JobOutcome> outcome_;

    std::thread worker_;
    std::atomic<bool> cancel_{false};
    std::mutex mutex_;
    std::condition_variable changed_;
    State state_ = State::Idle;
  };
}
