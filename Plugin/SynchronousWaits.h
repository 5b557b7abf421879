#pragma once
// The synchronous POST /disc/register requests waiting for their job's outcome. When Orthanc
// stops, every one is woken to answer at once (503, RestApi.h), and the stop waits, bounded,
// until they have answered: Orthanc stops its HTTP server right after the OrthancStopped change,
// and from then on an answer cannot be written any more (the client would see the connection
// closed), while a waiter left alone would hold that stop for DISC.SynchronousTimeout.
#include "JobOutcome.h"

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <set>

namespace disc
{
  class SynchronousWaits
  {
  public:
    // Counts a waiter on `outcome` from construction until it has answered (destruction); one
    // that comes once Orthanc stops is interrupted at once.
    class Waiter
    {
    public:
      Waiter(SynchronousWaits& waits, std::shared_ptr<JobOutcome> outcome);
      ~Waiter();
      Waiter(const Waiter&) = delete;
      Waiter& operator=(const Waiter&) = delete;

    private:
      SynchronousWaits& waits_;
      const std::shared_ptr<JobOutcome> outcome_;
    };

    // Interrupts every waiter and returns once all have answered, or after `bound`.
    void Stop(std::chrono::milliseconds bound);

  private:
    void Enter(const std::shared_ptr<JobOutcome>& outcome);
    void Leave(const std::shared_ptr<JobOutcome>& outcome);

    std::mutex mutex_;
    std::condition_variable left_;
    std::multiset<std::shared_ptr<JobOutcome>> waiting_;  // one entry per waiting request
    bool stopping_ = false;
  };
}
