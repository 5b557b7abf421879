#pragma once
// Follows the transfer jobs submitted for committed outputs (ResultForwarder.h) until they end,
// so that a transfer that fails later (the peer down or refusing) is seen like one that could
// not be submitted: `report` is called with the CBCT and the reason (the plugin logs a warning
// and lists a "failed" event in /disc/status). The registration stands either way. Kept in
// memory: transfers still running when Orthanc stops are no longer followed after a restart.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace disc
{
  class ForwardFollower
  {
  public:
    // The state of an Orthanc job ("Success", "Failure", anything else while it runs; empty when
    // Orthanc does not know it), and on failure the reason in `error`.
    using JobState = std::function<std::string(const std::string& jobId, std::string& error)>;
    using Report = std::function<void(const std::string& cbctSeriesId, const std::string& reason)>;

    ForwardFollower(JobState state, Report report, std::chrono::milliseconds period);
    ~ForwardFollower();

    // Follows `jobId`, the transfer of the outputs of `cbctSeriesId` to `peer` (starts the
    // follower's thread on the first call).
    void Follow(const std::string& jobId, const std::string& cbctSeriesId, const std::string& peer);
    // Stops following (bounded by one poll); Follow is ignored afterwards.
    void Stop();
    size_t Following() const;

  private:
    struct Transfer
    {
      std::string job;
      std::string cbct;
      std::string peer;
    };

    void Run();

    const JobState state_;
    const Report report_;
    const std::chrono::milliseconds period_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::vector<Transfer> transfers_;
    bool stopped_ = false;
    std::thread thread_;
  };
}
