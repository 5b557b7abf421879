#pragma once
// The bit arithmetic of the CUDA fill's masks (one bit per voxel, bit x % 32 of word x / 32 of
// a row along x), written for host and device so that it is tested without a GPU.
#include "../../HostDevice.h"

#include <cstdint>

namespace disc
{
  namespace cuda
  {
    // Word w of a row of `rowWords` words; 0 past either end.
    DISC_HD inline uint32_t WordAt(const uint32_t* row, int w, int rowWords)
    {
      return w >= 0 && w < rowWords ? row[w] : 0u;
    }

    // Bit t of the result: some bit of `row` is set at an x in [32 w + t - rx, 32 w + t + rx]
    // (rx <= 32, so the words w - 1 .. w + 1 hold them; bits past the row's ends are 0).
    DISC_HD inline uint32_t DilateAlongX(const uint32_t* row, int w, int rowWords, int rx)
    {
      const uint32_t current = row[w];
      const uint64_t low = (static_cast<uint64_t>(current) << 32) | WordAt(row, w - 1, rowWords);
      const uint64_t high = (static_cast<uint64_t>(WordAt(row, w + 1, rowWords)) << 32) | current;
      uint32_t reach = current;
      for (int s = 1; s <= rx; s++)
      {
        reach |= static_cast<uint32_t>(low >> (32 - s)) | static_cast<uint32_t>(high >> s);
      }
      return reach;
    }

    // The bits of word w for x in [x0, x1] (a range that overlaps the word).
    DISC_HD inline uint32_t RangeBits(int w, int x0, int x1)
    {
      const int low = x0 - 32 * w > 0 ? x0 - 32 * w : 0;
      const int high = x1 - 32 * w < 31 ? x1 - 32 * w : 31;
      const int width = high - low + 1;
      return (width >= 32 ? 0xffffffffu : (1u << width) - 1u) << low;
    }
  }
}
