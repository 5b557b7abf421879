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
    std::promise<std::shared_ptr<const ReviewVolumes>> promise;
    Slot slot, mine;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = entries_.begin(); it != entries_.end(); ++it)
      {
        if (it->first == key)
        {
          entries_.splice(entries_.begin(), entries_, it);
          slot = entries_.front().second;
          break;
        }
      }
      if (!slot)
      {
        // Make room first, so that the old volumes are freed before the new ones take memory
        // (a request still drawing from them keeps its own reference).
        while (entries_.size() >= capacity_)
        {
          entries_.pop_back();
        }
        mine = std::make_shared<std::shared_future<std::shared_ptr<const ReviewVolumes>>>(promise.get_future());
        entries_.emplace_front(key, mine);
      }
    }
    if (slot)
    {
      return slot->get();  // waits while another request builds it
    }
    // Ours to build, outside the lock.
    try
    {
      auto volumes = std::make_shared<const ReviewVolumes>(build_(key));
      promise.set_value(volumes);
      return volumes;
    }
    catch (...)
    {
      promise.set_exception(std::current_exception());  // for the requests waiting on it
      std::lock_guard<std::mutex> lock(mutex_);
      entries_.remove_if([&](const auto& entry) { return entry.second == mine; });  // the next request tries again
      throw;
    }
  }
}
