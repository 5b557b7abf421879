#pragma once
// A C++ job over the SDK's job API (OrthancPluginCreateJob / SubmitJob). Orthanc calls Step,
// Stop and Reset from one thread per job; progress and content may be updated from any thread
// (a worker the job starts), hence the mutex. Once submitted, Orthanc owns the job and
// deletes it through the finalize callback.
#include "OrthancApi.h"

#include <json/value.h>

#include <memory>
#include <mutex>
#include <string>

namespace disc
{
  class OrthancJob
  {
  public:
    explicit OrthancJob(std::string type);
    virtual ~OrthancJob() = default;
    OrthancJob(const OrthancJob&) = delete;
    OrthancJob& operator=(const OrthancJob&) = delete;

    // Returns the job identifier Orthanc assigned. Throws Exception(Server) (the job is then freed).
    static std::string Submit(std::unique_ptr<OrthancJob> job, int priority);

  protected:
    virtual OrthancPluginJobStepStatus Step() = 0;
    // The job left the running state (success, failure, pause, cancel, server shutdown).
    virtual void Stop(OrthancPluginJobStopReason reason) = 0;
    // A failed or cancelled job is about to run again.
    virtual void Reset() = 0;

    void UpdateProgress(float progress);
    void UpdateContent(const Json::Value& content);

  private:
    static void CallbackFinalize(void* job);
    static float CallbackGetProgress(void* job);
    static const char* CallbackGetContent(void* job);
    static const char* CallbackGetSerialized(void* job);
    static OrthancPluginJobStepStatus CallbackStep(void* job);
    static OrthancPluginErrorCode CallbackStop(void* job, OrthancPluginJobStopReason reason);
    static OrthancPluginErrorCode CallbackReset(void* job);

    std::string type_;
    std::mutex mutex_;
    float progress_ = 0;
    std::string content_ = "{}";
    std::string contentGiven_;  // the copy Orthanc reads, valid until its next call
  };
}
