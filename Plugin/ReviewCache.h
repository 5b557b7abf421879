#pragma once
// The review volumes of the registrations being looked at, built on first use (or warmed in the
// background when a job commits) and kept for the next slices: at most `capacity` registrations
// (each a few hundred MB on a 512x512x134 CBCT), the least recently used dropped first. A
// registration is built once: requests for it while it is being built wait for that build, and
// requests for the others are not held up by it.
#include "ReviewVolumes.h"

#include <functional>
#include <future>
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

    // Throws what the builder threw (and builds again on the next call).
    std::shared_ptr<const ReviewVolumes> Get(const std::string& key);

  private:
    // One registration's volumes, ready once its build ends (or its error).
    using Slot = std::shared_ptr<std::shared_future<std::shared_ptr<const ReviewVolumes>>>;

    const size_t capacity_;
    const Builder build_;
    std::mutex mutex_;
    std::list<std::pair<std::string, Slot>> entries_;  // most recent first
  };
}
