// The CUDA fill's mask arithmetic (FillBits.h) against a voxel-by-voxel reading of the same
// rule, on the host: these run without a GPU.
#include "backends/cuda/FillBits.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace disc
{
  namespace
  {
    bool BitAt(const std::vector<uint32_t>& row, int x)
    {
      return x >= 0 && x < 32 * static_cast<int>(row.size()) && (row[x / 32] >> (x % 32)) & 1u;
    }
  }

  TEST(FillBits, DilationAlongXMarksTheVoxelsWithASetBitWithinTheRadius)
  {
    std::mt19937 rng(15);
    for (int trial = 0; trial < 300; trial++)
    {
      const int rowWords = 1 + trial % 4;
      std::vector<uint32_t> row(rowWords);
      const bool sparse = trial % 3 == 0;  // an eighth of the bits set, else a quarter
      for (auto& word : row)
      {
        word = rng() & rng() & (sparse ? rng() : 0xffffffffu);
      }
      const int rx = trial % 33;
      for (int w = 0; w < rowWords; w++)
      {
        uint32_t expected = 0;
        for (int t = 0; t < 32; t++)
        {
          bool any = false;
          for (int x = 32 * w + t - rx; x <= 32 * w + t + rx; x++)
          {
            any = any || BitAt(row, x);
          }
          expected |= static_cast<uint32_t>(any) << t;
        }
        ASSERT_EQ(cuda::DilateAlongX(row.data(), w, rowWords, rx), expected)
          << "trial " << trial << ", word " << w << ", radius " << rx;
      }
    }
  }

  TEST(FillBits, RangeBitsAreTheRangesVoxelsInTheWord)
  {
    for (int w = 0; w < 3; w++)
    {
      for (int x0 = 0; x0 < 96; x0++)
      {
        for (int x1 = x0; x1 < 96; x1++)
        {
          if (x1 < 32 * w || x0 > 32 * w + 31)
          {
            continue;  // the fill asks only for words its range overlaps
          }
          uint32_t expected = 0;
          for (int t = 0; t < 32; t++)
          {
            const int x = 32 * w + t;
            expected |= static_cast<uint32_t>(x >= x0 && x <= x1) << t;
          }
          ASSERT_EQ(cuda::RangeBits(w, x0, x1), expected) << w << " " << x0 << " " << x1;
        }
      }
    }
  }

  TEST(FillBits, WordsPastTheRowReadAsEmpty)
  {
    const std::vector<uint32_t> row{0x80000001u};
    EXPECT_EQ(cuda::WordAt(row.data(), -1, 1), 0u);
    EXPECT_EQ(cuda::WordAt(row.data(), 1, 1), 0u);
    EXPECT_EQ(cuda::WordAt(row.data(), 0, 1), 0x80000001u);
    // Dilation by 1 reaches bits 0..1 and 30..31, never past the row's ends.
    EXPECT_EQ(cuda::DilateAlongX(row.data(), 0, 1, 1), 0xC0000003u);
  }
}
