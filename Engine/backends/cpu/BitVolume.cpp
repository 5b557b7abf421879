#include "BitVolume.h"

#include "CpuParallel.h"

#include <algorithm>

namespace disc
{
  void BitVolume::Reset(const std::array<int, 3>& size)
  {
    size_ = size;
    wordsPerRow_ = (static_cast<size_t>(size[0]) + 63) / 64;
    rows_ = static_cast<size_t>(size[1]) * size[2];
    words_.assign(rows_ * wordsPerRow_, 0);
  }

  void BitVolume::Clear()
  {
    std::fill(words_.begin(), words_.end(), 0);
  }

  void BitVolume::IntersectWith(const BitVolume& other)
  {
    for (size_t w = 0; w < words_.size(); w++)
    {
      words_[w] &= other.words_[w];
    }
  }

  void BitVolume::UniteWith(const BitVolume& other)
  {
    for (size_t w = 0; w < words_.size(); w++)
    {
      words_[w] |= other.words_[w];
    }
  }

  void BitVolume::Subtract(const BitVolume& other)
  {
    for (size_t w = 0; w < words_.size(); w++)
    {
      words_[w] &= ~other.words_[w];
    }
  }

  size_t BitVolume::Count() const
  {
    size_t count = 0;
    for (uint64_t word : words_)
    {
      count += static_cast<size_t>(__builtin_popcountll(word));
    }
    return count;
  }

  void BitVolume::UniteRowsAlong(const BitVolume& from, BitVolume& into, int axis, int radius,
                                 int threads)
  {
    const int ny = from.size_[1], count = from.size_[axis];
    const int64_t stride = axis == 1 ? 1 : ny;  // rows between neighbours along the axis
    const size_t words = from.wordsPerRow_;
    ParallelFor(static_cast<int64_t>(from.rows_), threads, [&](int64_t row) {
      const int at = static_cast<int>(axis == 1 ? row % ny : row / ny);
      uint64_t* out = &into.words_[row * words];
      std::fill(out, out + words, 0);
      for (int d = std::max(-radius, -at); d <= std::min(radius, count - 1 - at); d++)
      {
        const uint64_t* in = &from.words_[(row + d * stride) * words];
        for (size_t w = 0; w < words; w++)
        {
          out[w] |= in[w];
        }
      }
    });
  }

  void BitVolume::DilateInto(BitVolume& into, BitVolume& scratch,
                             const std::array<int, 3>& radius, int threads) const
  {
    for (BitVolume* other : {&into, &scratch})
    {
      if (other->size_ != size_)
      {
        other->Reset(size_);
      }
    }
    const size_t words = wordsPerRow_;
    // The bits past the end of a row stay clear, so that no axis carries them back in.
    const int tail = size_[0] % 64;
    const uint64_t lastWordMask = tail == 0 ? ~uint64_t{0} : (uint64_t{1} << tail) - 1;

    // Along x, within each row: every bit spreads `radius[0]` places either way, across the
    // row's word boundaries.
    ParallelFor(static_cast<int64_t>(rows_), threads, [&](int64_t row) {
      const uint64_t* in = &words_[row * words];
      uint64_t* out = &into.words_[row * words];
      for (size_t w = 0; w < words; w++)
      {
        const uint64_t before = w > 0 ? in[w - 1] : 0;
        const uint64_t after = w + 1 < words ? in[w + 1] : 0;
        uint64_t spread = in[w];
        for (int d = 1; d <= radius[0]; d++)
        {
          spread |= (in[w] << d) | (before >> (64 - d)) | (in[w] >> d) | (after << (64 - d));
        }
        out[w] = spread;
      }
      out[words - 1] &= lastWordMask;
    });

    // Along y, then z: a row becomes the union of the rows within the radius.
    UniteRowsAlong(into, scratch, 1, radius[1], threads);
    UniteRowsAlong(scratch, into, 2, radius[2], threads);
  }
}
