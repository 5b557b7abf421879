#include "SynchronousWaits.h"

namespace disc
{
  SynchronousWaits::Waiter::Waiter(SynchronousWaits& waits, std::shared_ptr<JobOutcome> outcome) :
    waits_(waits),
    outcome_(std::move(outcome))
  {
    waits_.Enter(outcome_);
  }

  SynchronousWaits::Waiter::~Waiter()
  {
    waits_.Leave(outcome_);
  }

  void SynchronousWaits::Enter(const std::shared_ptr<JobOutcome>& outcome)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_.insert(outcome);
    if (stopping_)
    {
      outcome->Interrupt();
    }
  }

  void SynchronousWaits::Leave(const std::shared_ptr<JobOutcome>& outcome)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_.erase(waiting_.find(outcome));
    left_.notify_all();
  }

  void SynchronousWaits::Stop(std::chrono::milliseconds bound)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    stopping_ = true;
    for (const std::shared_ptr<JobOutcome>& outcome : waiting_)
    {
      outcome->Interrupt();
    }
    left_.wait_for(lock, bound, [this] { return waiting_.empty(); });
  }
}
