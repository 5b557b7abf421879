#include "BackgroundTasks.h"

namespace disc
{
  BackgroundTasks::~BackgroundTasks()
  {
    Stop();
  }

  void BackgroundTasks::Start()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!worker_.joinable())
    {
      stopping_ = false;
      worker_ = std::thread(&BackgroundTasks::Run, this);
    }
  }

  void BackgroundTasks::Stop()
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
      tasks_.clear();
    }
    wake_.notify_all();
    if (worker_.joinable())
    {
      worker_.join();
    }
  }

  void BackgroundTasks::Post(std::function<void()> task)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      tasks_.push_back(std::move(task));
    }
    wake_.notify_one();
  }

  void BackgroundTasks::SetPeriodic(std::chrono::milliseconds period, std::function<void()> task)
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      period_ = period;
      periodic_ = std::move(task);
    }
    wake_.notify_one();
  }

  void BackgroundTasks::Run()
  {
    auto due = std::chrono::steady_clock::now();
    for (;;)
    {
      std::function<void()> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait_until(lock, due, [this] { return stopping_ || !tasks_.empty(); });
        if (stopping_)
        {
          return;
        }
        if (!tasks_.empty())
        {
          task = std::move(tasks_.front());
          tasks_.pop_front();
        }
        else
        {
          due = std::chrono::steady_clock::now() + period_;
          task = periodic_;
        }
      }
      if (task)
      {
        task();  // tasks catch their own errors
      }
    }
  }
}
