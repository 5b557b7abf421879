#pragma once
// How a registration job ended, typed, for whoever waits on it (a synchronous POST): success
// with the job's content, or failure with the error's kind and message. Shared between the job
// (which Orthanc owns and deletes) and the waiter, so either may go first. When Orthanc stops,
// Interrupt wakes the waiters without an outcome: Orthanc's HTTP server waits for its requests
// to end before it stops, so a waiter must not hold it for DISC.SynchronousTimeout.
#include "Exception.h"

#include <json/value.h>

#include <condition_variable>
#include <mutex>
#include <string>

namespace disc
{
  class JobOutcome
  {
  public:
    void Succeed(const Json::Value& content);
    void Fail(ErrorKind kind, const std::string& message);

    // Waits until the job ended, `seconds` passed or Interrupt was called; true when it ended.
    bool WaitFor(double seconds);

    // Wakes every waiter, and makes later waits return at once (Orthanc is stopping).
    void Interrupt();
    bool Interrupted() const;

    // Valid once WaitFor returned true.
    bool Succeeded() const;
    ErrorKind Kind() const;
    const std::string& Message() const;
    const Json::Value& Content() const;

  private:
    void End(bool succeeded, ErrorKind kind, const std::string& message, const Json::Value& content);

    mutable std::mutex mutex_;
    std::condition_variable ended_;
    bool done_ = false;
    bool interrupted_ = false;
    bool succeeded_ = false;
    ErrorKind kind_ = ErrorKind::Internal;
    std::string message_;
    Json::Value content_;
  };
}
