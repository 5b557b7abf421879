#pragma once
// One CT -> CBCT registration as an Orthanc job ("DISC" in /jobs). The work runs on a thread of
// its own so that Step returns within a fraction of a second: Orthanc only delivers a cancel or
// pause (through Stop) between steps, and Stop raises the engine's cancel flag, which the
// rigid and deformable stages check every iteration.
//
// The data path, top to bottom in Execute: download the series -> ReadDicomCase ->
// RegisterCase -> WriteDicomCase -> journal the output UIDs (ResultRegistry::BeginCommit) ->
// PendingUpload. The commit itself (the registry entry, then the outputs' marks, then the
// transfer to "ForwardTo" submitted as an Orthanc job, ResultForwarder.h) runs in Step, on
// Orthanc's job thread: Orthanc delivers a cancel only between steps, so a job that commits is
// never cancelled, and a cancelled (or paused) job discards what it uploaded and has sent
// nothing anywhere. A failure discards it too. A job whose claim another node took over (its
// lease ran out, ClaimRules.h) stops, discards and leaves the entry alone; its commit would be
// refused anyway.
// Progress follows the stages (RunContext); content while running: CT, CBCT, Parameters, Stage;
// on success the results, the metrics, the seconds of each stage ("Stages") and "Forward" when
// "ForwardTo" is set (the transfer submitted and its job, or why it was not); on failure
// "Error" (the reason) and "ErrorKind".
#include "AutomationEvents.h"
#include "Configuration.h"
#include "ForwardFollower.h"
#include "JobOutcome.h"
#include "OrthancJob.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"
#include "ResultUploader.h"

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
    // `entry` is the registry entry this job fulfils (claimed by the caller); `config` gives the
    // outputs' descriptions, the REG grid and the peer to forward to; `store` marks and removes
    // outputs; a failed automatic job or forward is recorded in `events`; `forwards` follows the
    // transfer once submitted; `outcome` receives the job's end (success or failure) for a
    // synchronous request.
    RegistrationJob(RegistrationRequest request, RegistrationEntry entry, const Configuration& config,
                    ResultRegistry& registry, IResultStore& store, AutomationEvents& events,
                    ForwardFollower& forwards, bool automatic, std::shared_ptr<JobOutcome> outcome);
    ~RegistrationJob() override;

    // How many registrations run at once; more jobs wait (cancellable) for a slot.
    static void SetConcurrency(int slots);
    // Jobs of this plugin that are waiting for a slot / running.
    static int WaitingCount();
    static int RunningCount();

    // Orthanc is stopping: every job's worker stops at its next cancel check, and a job that
    // starts after this starts cancelled. A worker left running would go on uploading while
    // Orthanc closes its index. The registry entries stay this node's, and the recovery at the
    // next start resubmits them (as after a crash).
    static void CancelAllForStop();

  protected:
    OrthancPluginJobStepStatus Step() override;
    void Stop(OrthancPluginJobStopReason reason) override;
    void Reset() override;

  private:
    enum class State
    {
      Idle,
      Running,
      Uploaded,  // ready to commit
      Succeeded,
      Failed
    };

    void Work();
    Json::Value Execute();
    bool Commit();
    void Forward();
    void Discard();
    void Finish(State state);
    void Report(double fraction, const std::string& stage);
    void JoinWorker();
    Json::Value BaseContent() const;

    const RegistrationRequest request_;
    const RegistrationEntry entry_;
    const OutputOptions outputs_;
    const std::string forwardTo_;
    ResultRegistry& registry_;
    IResultStore& store_;
    AutomationEvents& events_;
    ForwardFollower& forwards_;
    const bool automatic_;
    const std::shared_ptr<JobOutcome> outcome_;

    std::thread worker_;
    std::atomic<bool> cancel_{false};
    std::atomic<bool> lost_{false};  // the claim went to another node: stop, discard, write nothing
    std::mutex mutex_;
    std::condition_variable changed_;
    State state_ = State::Idle;
    std::unique_ptr<PendingUpload> pending_;  // from the first upload to the commit or discard
    Json::Value content_;                     // the content to commit
    UploadedResults stored_;                  // the outputs, to forward once committed
  };
}
