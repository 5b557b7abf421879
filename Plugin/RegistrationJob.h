#pragma once
// One CT -> CBCT registration as an Orthanc job ("DISC" in /jobs). The work runs on a thread of
// its own so that Step returns within a fraction of a second: Orthanc only delivers a cancel or
// pause (through Stop) between steps, and Stop raises the engine's cancel flag, which the
// rigid and deformable stages check every iteration.
//
// Progress: downloading the series, then the task (rigid stage, each demons level), then the
// upload. Content while running: CT, CBCT, Parameters, Stage; on success the job's results
// (see ResultContent), with "Forward" when "ForwardTo" is set (ResultForwarder.h); on failure
// "Error" (the reason) and "ErrorKind".
#include "AutomationEvents.h"
#include "Configuration.h"
#include "OrthancJob.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace disc
{
  class RegistrationJob : public OrthancJob
  {
  public:
    // `config` gives the outputs' descriptions, the REG grid and the peer to forward to; a
    // failed automatic job is recorded in `events`.
    RegistrationJob(RegistrationRequest request, const Configuration& config, ResultRegistry& registry,
                    AutomationEvents& events, bool automatic);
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
    void Execute();
    void Finish(State state);
    void Report(double fraction, const std::string& stage);
    void JoinWorker();
    Json::Value BaseContent() const;

    const RegistrationRequest request_;
    const OutputDescriptions descriptions_;
    const double regGridSpacingMm_;
    const std::string forwardTo_;
    ResultRegistry& registry_;
    AutomationEvents& events_;
    const bool automatic_;

    std::thread worker_;
    std::atomic<bool> cancel_{false};
    std::mutex mutex_;
    std::condition_variable changed_;
    State state_ = State::Idle;
  };
}
