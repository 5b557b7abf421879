#pragma once
// How a registration job ended, typed, for whoever waits on it (a synchronous POST): success
// with the job's content, or failure with the error's kind and message. Shared between the job
// (which Orthanc owns and deletes) and the waiter, so either may go first.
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

    // Waits until the job ended.
    void Wait();

    // Valid once Wait returned.
    bool Succeeded() const;
    ErrorKind Kind() const;
    const std::string& Message() const;
    const Json::Value& Content() const;

  private:
    void End(bool succeeded, ErrorKind kind, const std::string& message, const Json::Value& content);

    mutable std::mutex mutex_;
    std::condition_variable ended_;
    bool done_ = false;
    bool succeeded_ = false;
    ErrorKind kind_ = ErrorKind::Internal;
    std::string message_;
    Json::Value content_;
  };
}
