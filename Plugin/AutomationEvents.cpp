#include "AutomationEvents.h"

#include <ctime>

namespace disc
{
  std::string UtcTimestamp()
  {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof(text), "%Y%m%dT%H%M%S", &utc);
    return text;
  }

  void AutomationEvents::Record(const std::string& outcome, const std::string& seriesId, const std::string& reason)
  {
    Json::Value event(Json::objectValue);
    event["Time"] = UtcTimestamp();
    event["Outcome"] = outcome;
    event["Series"] = seriesId;
    event["Reason"] = reason;
    std::lock_guard<std::mutex> lock(mutex_);
    events_.push_front(event);
    if (events_.size() > kCapacity)
    {
      events_.pop_back();
    }
  }

  Json::Value AutomationEvents::ToJson() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Json::Value list(Json::arrayValue);
    for (const Json::Value& event : events_)
    {
      list.append(event);
    }
    return list;
  }

  size_t AutomationEvents::Size() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return events_.size();
  }
}
