#include "ReviewCache.h"

namespace disc
{
  ReviewCache::ReviewCache(size_t capacity, Builder build) :
    capacity_(capacity == 0 ? 1 : capacity),
    build_(std::move(build))
  {
  }

  std::shared_ptr<const ReviewVolumes> ReviewCache::Get(const std::string& key)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it)
    {
      if (it->first == key)
      {
        entries_.splice(entries_.begin(), entries_, it);
        return entries_.front().second;
      }
    }
    // Make room first, so that the old volumes are freed before the new ones take memory
    // (a request still drawing from them keeps its own reference).
    while (entries_.size() >= capacity_)
    {
      entries_.pop_back();
    }
    auto volumes = std::make_shared<const ReviewVolumes>(build_(key));
    entries_.emplace_front(key, volumes);
    return volumes;
  }
}
