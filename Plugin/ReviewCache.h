#pragma once
// The review volumes of the registrations being looked at, built on first use and kept for the
// next slices: at most `capacity` registrations (each a few hundred MB on a 512x512x134 CBCT),
// the least recently used dropped first. Building happens under the cache's lock, so that the
// page's parallel requests for a new registration build it once.
#include "ReviewVolumes.h"

#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

namespace disc
{
  class ReviewCache
  {
  public:
    using Builder = std::function<ReviewVolumes(const std::string& key)>;

    ReviewCache(size_t capacity, Builder build);

    std::shared_ptr<const ReviewVolumes> Get(const std::string& key);

  private:
    const size_t capacity_;
    const Builder build_;
    std::mutex mutex_;
    std::list<std::pair<std::string, std::shared_ptr<const ReviewVolumes>>> entries_;  // most recent first
  };
}
