#pragma once
// What the automatic processing decided not to do, or failed at, with the reason: a CBCT that
// matched no planning CT, a series taken for something else than a CBCT, a job that failed, a
// delivery that did not reach its peer. Kept in memory (the newest kCapacity) for /disc/status,
// so that a skipped fraction is visible without reading the log.
#include <json/value.h>

#include <deque>
#include <mutex>
#include <string>

namespace disc
{
  // The current UTC time as YYYYMMDDTHHMMSS (the "Time" of events and of registry records).
  std::string UtcTimestamp();

  class AutomationEvents
  {
  public:
    static const size_t kCapacity = 200;

    // `outcome`: "skipped" or "failed"; `seriesId`: the Orthanc series concerned.
    void Record(const std::string& outcome, const std::string& seriesId, const std::string& reason);

    // Newest first: [{"Time", "Outcome", "Series", "Reason"}].
    Json::Value ToJson() const;
    size_t Size() const;

  private:
    mutable std::mutex mutex_;
    std::deque<Json::Value> events_;
  };
}
