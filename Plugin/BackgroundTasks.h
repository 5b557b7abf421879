#pragma once
// One worker thread running queued tasks in order, for work that must not run inside Orthanc's
// change callback (which may not call the REST API): the start-up recovery, saving the
// registry after a deletion, and a periodic task between them (following the other nodes,
// leases). Stop drops the tasks not begun and waits for the running one.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace disc
{
  class BackgroundTasks
  {
  public:
    ~BackgroundTasks();

    void Start();
    void Stop();
    void Post(std::function<void()> task);  // never blocks on the task
    // Runs `task` every `period` from now on, when no posted task waits.
    void SetPeriodic(std::chrono::milliseconds period, std::function<void()> task);

  private:
    void Run();

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::function<void()>> tasks_;
    std::function<void()> periodic_;
    std::chrono::milliseconds period_{1000};
    bool stopping_ = false;
    std::thread worker_;
  };
}
