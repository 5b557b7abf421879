#pragma once
// Host memory for the full-resolution downloads, allocated and touched while the levels run
// on the device: a fresh std::vector costs its page faults on first write (for 512x512x136
// floats about as long as the copy into it), and this moves them out of the time after the
// levels. Each vector is touched by a thread of its own: one thread for all of them took
// longer than the levels at 512 (seven images of 57 ms each against 0.15 s). A download that
// finds no vector ready allocates its own.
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
      for (int i = 0; i < count; i++)
      {
        try
        {
          pending_.push_back(
            std::async(std::launch::async, [voxels]() { return std::vector<float>(voxels); }));
        }
        catch (const std::system_error&)
        {
          break;  // no thread to be had: the other downloads allocate their own memory
        }
      }
    }

    // One of them, waiting for its thread if it is still at work; empty when none of `voxels`
    // floats is left.
    std::vector<float> Take(size_t voxels)
    {
      if (voxels != voxels_)
      {
        return {};
      }
      while (!pending_.empty())
      {
        std::future<std::vector<float>> next = std::move(pending_.back());
        pending_.pop_back();
        try
        {
          return next.get();
        }
        catch (const std::bad_alloc&)
        {
          // the download allocates its own, or reports the shortage itself
        }
      }
      return {};
    }

    void Discard()
    {
      for (auto& image : pending_)
      {
        image.wait();
      }
      pending_.clear();
    }

  private:
    size_t voxels_ = 0;
    std::vector<std::future<std::vector<float>>> pending_;
  };
}
