// The fill's voxel sets: row extraction across word boundaries, box dilation clipped to the
// grid (against a check of every voxel in the box) and visits in index order, on a grid whose
// rows do not fill whole words.
#include "backends/cpu/BitVolume.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <random>
#include <set>

namespace disc
{
  namespace
  {
    const std::array<int, 3> kSize{{150, 6, 5}};  // rows of 3 words, the last one partial

    size_t Index(int x, int y, int z)
    {
      return (static_cast<size_t>(z) * kSize[1] + y) * kSize[0] + x;
    }

    std::set<size_t> RandomVoxels(unsigned seed, double share)
    {
      std::mt19937 random(seed);
      std::bernoulli_distribution pick(share);
      std::set<size_t> voxels;
      for (size_t v = 0; v < static_cast<size_t>(kSize[0]) * kSize[1] * kSize[2]; v++)
      {
        if (pick(random))
        {
          voxels.insert(v);
        }
      }
      return voxels;
    }

    BitVolume SetOf(const std::set<size_t>& voxels)
    {
      BitVolume set;
      set.Reset(kSize);
      for (size_t v : voxels)
      {
        set.Insert(v / kSize[0], static_cast<int>(v % kSize[0]));
      }
      return set;
    }

    std::vector<size_t> Members(const BitVolume& set)
    {
      std::vector<size_t> members;
      set.ForEach([&](size_t v) { members.push_back(v); });
      return members;
    }
  }

  TEST(BitVolume, RowBitsMatchMembershipAcrossWordBoundaries)
  {
    const auto voxels = RandomVoxels(1, 0.4);
    const BitVolume set = SetOf(voxels);
    for (int x0 : {0, 57, 60, 63, 64, 120, 129})
    {
      const int x1 = std::min(x0 + 20, kSize[0] - 1);
      const uint64_t bits = set.RowBits(x0, x1, 4, 3);
      for (int x = x0; x <= x1; x++)
      {
        EXPECT_EQ((bits >> (x - x0)) & 1, voxels.count(Index(x, 4, 3)))
            << "x0 " << x0 << " x " << x;
      }
      EXPECT_EQ(bits >> (x1 - x0 + 1), 0u) << "no bit past x1 for x0 " << x0;
    }
  }

  TEST(BitVolume, DilationIsTheClippedBoxAroundEveryMember)
  {
    const auto voxels = RandomVoxels(2, 0.01);
    const std::array<int, 3> radius{{3, 2, 1}};
    BitVolume dilated, scratch;
    SetOf(voxels).DilateInto(dilated, scratch, radius, 2);
    std::set<size_t> expected;
    for (size_t v : voxels)
    {
      const int x = static_cast<int>(v % kSize[0]), y = static_cast<int>(v / kSize[0] % kSize[1]),
                z = static_cast<int>(v / (kSize[0] * kSize[1]));
      for (int dz = -radius[2]; dz <= radius[2]; dz++)
        for (int dy = -radius[1]; dy <= radius[1]; dy++)
          for (int dx = -radius[0]; dx <= radius[0]; dx++)
          {
            const int p[3] = {x + dx, y + dy, z + dz};
            if (p[0] >= 0 && p[0] < kSize[0] && p[1] >= 0 && p[1] < kSize[1] && p[2] >= 0 &&
                p[2] < kSize[2])
            {
              expected.insert(Index(p[0], p[1], p[2]));
            }
          }
    }
    ASSERT_GT(expected.size(), voxels.size());
    const auto visited = Members(dilated);
    EXPECT_EQ(std::set<size_t>(visited.begin(), visited.end()), expected);
    EXPECT_EQ(visited.size(), expected.size()) << "each voxel once, none in a row's padding";
  }

  TEST(BitVolume, SetOperationsMembershipAndVisitsInIndexOrder)
  {
    const auto first = RandomVoxels(3, 0.5), second = RandomVoxels(4, 0.5);
    std::vector<size_t> both, either, onlyFirst;
    for (size_t v = 0; v < static_cast<size_t>(kSize[0]) * kSize[1] * kSize[2]; v++)
    {
      const bool inFirst = first.count(v) > 0, inSecond = second.count(v) > 0;
      if (inFirst && inSecond) both.push_back(v);
      if (inFirst || inSecond) either.push_back(v);
      if (inFirst && !inSecond) onlyFirst.push_back(v);
    }
    BitVolume intersection = SetOf(first), unionSet = SetOf(first), difference = SetOf(first);
    intersection.IntersectWith(SetOf(second));
    unionSet.UniteWith(SetOf(second));
    difference.Subtract(SetOf(second));
    EXPECT_EQ(Members(intersection), both);
    EXPECT_EQ(Members(unionSet), either);
    EXPECT_EQ(Members(difference), onlyFirst);
    EXPECT_EQ(unionSet.Count(), either.size());
    EXPECT_TRUE(difference.Contains(onlyFirst.front()));
    EXPECT_FALSE(difference.Contains(both.front()));
  }
}
