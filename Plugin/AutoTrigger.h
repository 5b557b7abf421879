#pragma once
// Automatic registration on arrival. Orthanc's change callback only enqueues the identifier of
// each StableSeries (the REST API must not be called from inside it); a worker thread then
// classifies the series, chooses the patient's planning CT and submits one job per new pair.
// Our own outputs are ignored and a pair already registered (or tried since start-up) is not
// submitted again; a REST request registers a pair again on demand. Every other series that is
// not submitted (not a CBCT, no planning CT, already registered, an error) is logged as a
// WARNING and recorded, with its reason, in AutomationEvents.
#include "AutomationEvents.h"
#include "Configuration.h"
#include "DicomStore.h"
#include "Log.h"
#include "RegistrationRequest.h"
#include "ResultRegistry.h"

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <set>
#include <string>
#include <thread>

namespace disc
{
  class AutoTrigger
  {
  public:
    using Submitter = std::function<void(const RegistrationRequest& request)>;
    using Logger = std::function<void(LogLevel level, const std::string& message)>;

    AutoTrigger(IDicomStore& store, const Configuration& config, ResultRegistry& registry,
                AutomationEvents& events, Submitter submit, Logger log);
    ~AutoTrigger();

    void Start();
    void Stop();  // waits for the series being processed; drops the rest of the queue

    // Safe to call from the change callback: never blocks on Orthanc.
    void Enqueue(const std::string& seriesId);

    // What the worker does with one series; logs and returns a line saying what was decided.
    std::string Process(const std::string& seriesId);

  private:
    void Run();
    std::string Decide(const std::string& seriesId, bool& skipped);

    IDicomStore& store_;
    const Configuration& config_;
    ResultRegistry& registry_;
    AutomationEvents& events_;
    Submitter submit_;
    Logger log_;

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::string> queue_;
    std::set<std::string> triedPairs_;
    bool stopping_ = false;
    std::thread worker_;
  };
}
