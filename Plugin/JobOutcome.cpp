#include "JobOutcome.h"

#include <chrono>

namespace disc
{
  void JobOutcome::Succeed(const Json::Value& content)
  {
    End(true, ErrorKind::Internal, std::string(), content);
  }

  void JobOutcome::Fail(ErrorKind kind, const std::string& message)
  {
    End(false, kind, message, Json::Value());
  }

  void JobOutcome::End(bool succeeded, ErrorKind kind, const std::string& message, const Json::Value& content)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (done_)
    {
      return;  // a job Orthanc retries after a failure keeps its first outcome for the waiter
    }
    done_ = true;
    succeeded_ = succeeded;
    kind_ = kind;
    message_ = message;
    content_ = content;
    ended_.notify_all();
  }

  bool JobOutcome::WaitFor(double seconds)
  {
    std::unique_lock<std::mutex> lock(mutex_);
    ended_.wait_for(lock, std::chrono::duration<double>(seconds), [this] { return done_ || interrupted_; });
    return done_;
  }

  void JobOutcome::Interrupt()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    interrupted_ = true;
    ended_.notify_all();
  }

  bool JobOutcome::Interrupted() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return interrupted_;
  }

  bool JobOutcome::Succeeded() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return succeeded_;
  }

  ErrorKind JobOutcome::Kind() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return kind_;
  }

  const std::string& JobOutcome::Message() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return message_;
  }

  const Json::Value& JobOutcome::Content() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return content_;
  }
}
