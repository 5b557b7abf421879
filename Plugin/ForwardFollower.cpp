#include "ForwardFollower.h"

#include <algorithm>

namespace disc
{
  ForwardFollower::ForwardFollower(JobState state, Report report, std::chrono::milliseconds period) :
    state_(std::move(state)),
    report_(std::move(report)),
    period_(period)
  {
  }

  ForwardFollower::~ForwardFollower()
  {
    Stop();
  }

  void ForwardFollower::Follow(const std::string& jobId, const std::string& cbctSeriesId, const std::string& peer)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_)
    {
      return;
    }
    transfers_.push_back({jobId, cbctSeriesId, peer});
    if (!thread_.joinable())
    {
      thread_ = std::thread(&ForwardFollower::Run, this);
    }
  }

  void ForwardFollower::Stop()
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
      changed_.notify_all();
    }
    if (thread_.joinable())
    {
      thread_.join();
    }
  }

  size_t ForwardFollower::Following() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return transfers_.size();
  }

  void ForwardFollower::Run()
  {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopped_)
    {
      changed_.wait_for(lock, period_, [this] { return stopped_; });
      if (stopped_)
      {
        return;
      }
      std::vector<Transfer> transfers = transfers_;
      lock.unlock();  // the job states are REST calls: Follow must not wait for them
      std::vector<std::string> ended;
      for (const Transfer& transfer : transfers)
      {
        try
        {
          std::string error;
          const std::string state = state_(transfer.job, error);
          if (state == "Failure")
          {
            report_(transfer.cbct, "results of CBCT " + transfer.cbct + " not forwarded to " + transfer.peer +
                                     ": transfer job " + transfer.job + " failed: " + error);
          }
          if (state.empty() || state == "Success" || state == "Failure")
          {
            ended.push_back(transfer.job);
          }
        }
        catch (...)
        {
          ended.push_back(transfer.job);  // never a reason to end the thread; nothing more to learn
        }
      }
      lock.lock();
      transfers_.erase(std::remove_if(transfers_.begin(), transfers_.end(),
                                      [&](const Transfer& t) {
                                        return std::find(ended.begin(), ended.end(), t.job) != ended.end();
                                      }),
                       transfers_.end());
    }
  }
}
