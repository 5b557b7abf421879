#pragma once
// Host memory for the full-resolution downloads, allocated and touched by a thread of its own
// while the levels run on the device: a fresh std::vector costs its page faults on first
// write (for 512x512x136 floats about as long as the copy into it), and this moves them out of
// the time after the levels. A download that finds no vector ready allocates its own.
#include <cstddef>
#include <future>
#include <new>
#include <system_error>
#include <vector>

namespace disc
{
  class HostImageStock
  {
  public:
    HostImageStock() = default;
    HostImageStock(const HostImageStock&) = delete;
    HostImageStock& operator=(const HostImageStock&) = delete;

    ~HostImageStock()
    {
      Discard();
    }

    // Starts preparing `count` zero-filled vectors of `voxels` floats (after dropping any left).
    void Start(size_t voxels, int count)
    {
      Discard();
      voxels_ = voxels;
      try
      {
        pending_ = std::async(std::launch::async, [voxels, count]() {
          std::vector<std::vector<float>> images;
          for (int i = 0; i < count; i++)
          {
            images.emplace_back(voxels);
          }
          return images;
        });
      }
      catch (const std::system_error&)
      {
        // No thread to be had: the downloads allocate their own memory, as without a stock.
      }
    }

    // One of them, waiting for the thread if it is still at work; empty when none of `voxels`
    // floats is left.
    std::vector<float> Take(size_t voxels)
    {
      if (voxels != voxels_)
      {
        return {};
      }
      if (pending_.valid())
      {
        try
        {
          ready_ = pending_.get();
        }
        catch (const std::bad_alloc&)
        {
          ready_.clear();  // the download allocates its own, or reports the shortage itself
        }
      }
      if (ready_.empty())
      {
        return {};
      }
      std::vector<float> image = std::move(ready_.back());
      ready_.pop_back();
      return image;
    }

    void Discard()
    {
      if (pending_.valid())
      {
        pending_.wait();
        pending_ = {};
      }
      ready_.clear();
    }

  private:
    size_t voxels_ = 0;
    std::future<std::vector<std::vector<float>>> pending_;
    std::vector<std::vector<float>> ready_;
  };
}
