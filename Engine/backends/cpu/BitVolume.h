#pragma once
// A set of voxels of a grid, one bit per voxel, each row padded to whole 64-bit words. The
// weighted fill asks "which of these few voxels of a row are known" for every neighbourhood
// row of every candidate, and grows its frontier by a box after each pass; on bits these are
// a few word operations instead of a mispredicted test per voxel. Padding rows to words also
// lets threads write disjoint rows without sharing a word.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace disc
{
  class BitVolume
  {
  public:
    // An empty set on a grid of `size` voxels (x fastest).
    void Reset(const std::array<int, 3>& size);
    void Clear();

    // Voxel x of row `row` (the row of (y, z) is y + z * size[1]): the caller walks rows, and
    // a voxel index would cost a division per voxel here.
    void Insert(size_t row, int x) { words_[row * wordsPerRow_ + (x >> 6)] |= uint64_t{1} << (x & 63); }
    bool Contains(size_t voxel) const { return (words_[WordIndex(voxel)] & Bit(voxel)) != 0; }

    // Bit k set where voxel (x0 + k, y, z) is in the set, for x0 <= x0 + k <= x1, x1 - x0 < 63.
    uint64_t RowBits(int x0, int x1, int y, int z) const
    {
      const uint64_t* row = &words_[RowStart(y, z)];
      const int first = x0 >> 6, shift = x0 & 63, count = x1 - x0 + 1;
      uint64_t bits = row[first] >> shift;
      if (shift + count > 64)
      {
        bits |= row[first + 1] << (64 - shift);
      }
      return bits & ((uint64_t{1} << count) - 1);
    }

    // `into` becomes this set dilated by a box of half-size `radius` (< 64 along x), clipped
    // to the grid; `scratch` is working space. Each axis in turn, rows in parallel.
    void DilateInto(BitVolume& into, BitVolume& scratch, const std::array<int, 3>& radius,
                    int threads) const;

    // Set operations with a set on the same grid, word by word.
    void IntersectWith(const BitVolume& other);
    void UniteWith(const BitVolume& other);
    void Subtract(const BitVolume& other);
    size_t Count() const;

    // visit(voxel) for every voxel of the set, in increasing index order.
    template <typename Visit>
    void ForEach(const Visit& visit) const
    {
      const size_t nx = size_[0];
      for (size_t row = 0; row < rows_; row++)
      {
        for (size_t w = 0; w < wordsPerRow_; w++)
        {
          for (uint64_t bits = words_[row * wordsPerRow_ + w]; bits != 0; bits &= bits - 1)
          {
            visit(row * nx + w * 64 + static_cast<size_t>(__builtin_ctzll(bits)));
          }
        }
      }
    }

  private:
    // `into`'s row (y, z) becomes the union of `from`'s rows within `radius` along `axis`
    // (1: y, 2: z).
    static void UniteRowsAlong(const BitVolume& from, BitVolume& into, int axis, int radius,
                               int threads);
    size_t RowStart(int y, int z) const
    {
      return (static_cast<size_t>(z) * size_[1] + y) * wordsPerRow_;
    }
    size_t WordIndex(size_t voxel) const
    {
      const size_t nx = size_[0];
      return voxel / nx * wordsPerRow_ + voxel % nx / 64;
    }
    uint64_t Bit(size_t voxel) const { return uint64_t{1} << (voxel % size_[0] % 64); }

    std::array<int, 3> size_{{0, 0, 0}};
    size_t wordsPerRow_ = 0;
    size_t rows_ = 0;
    std::vector<uint64_t> words_;
  };
}
