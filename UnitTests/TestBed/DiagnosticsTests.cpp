#include "DiscMaskCensus.h"
#include "TissueRegions.h"

#include <gtest/gtest.h>

using namespace disc;

namespace
{
  Geometry Grid(int n)
  {
    Geometry g;
    g.size = {{n, n, n}};
    g.spacing = {{1, 1, 1}};
    return g;
  }
}

TEST(TissueRegions, DilateBoxReachesTheRadiusAlongEachAxis)
{
  Mask m(Grid(9), 0);
  m.At(4, 4, 4) = 1;
  const Mask d = DilateBox(m, {{2, 1, 0}});
  size_t count = 0;
  for (uint8_t v : d.voxels)
  {
    count += v;
  }
  EXPECT_EQ(count, 5u * 3u * 1u);
  EXPECT_EQ(d.At(2, 3, 4), 1);
  EXPECT_EQ(d.At(1, 4, 4), 0);
  EXPECT_EQ(d.At(4, 4, 5), 0);
}

TEST(TissueRegions, PartitionTheBodyFirstMatchWins)
{
  const Geometry g = Grid(30);
  Image primary(g, 40);     // soft tissue
  Mask body(g, 1), fov(g, 0);
  for (int k = 0; k < 30; k++)
    for (int j = 0; j < 30; j++)
      for (int i = 0; i < 30; i++)
      {
        fov.At(i, j, k) = i < 25;
        if (i < 3) primary.At(i, j, k) = -1000;  // air, inside the FOV but near nothing else
        if (i >= 10 && i < 13) primary.At(i, j, k) = 700;  // bone
      }
  const auto regions = TissueRegions(primary, body, fov);
  ASSERT_EQ(regions.size(), 5u);
  size_t total = 0;
  for (const auto& r : regions)
  {
    for (uint8_t v : r.mask.voxels)
    {
      total += v;
    }
  }
  EXPECT_EQ(total, g.VoxelCount());  // every body voxel in exactly one region
  EXPECT_EQ(regions[0].mask.At(27, 5, 5), 1);  // outside FOV
  EXPECT_EQ(regions[1].mask.At(20, 5, 5), 1);  // within 10 mm of the FOV's border
  EXPECT_EQ(regions[2].mask.At(5, 5, 5), 1);   // within 3 mm of air
  EXPECT_EQ(regions[2].mask.At(1, 5, 5), 1);   // air itself
  EXPECT_EQ(regions[3].mask.At(11, 5, 5), 1);  // bone
  EXPECT_EQ(regions[4].mask.At(8, 5, 5), 1);   // soft tissue
}

TEST(DiscMaskCensus, NamesEachConditionOfTheMask)
{
  const Geometry g = Grid(12);
  Image fixed(g, 0), warped(g, 0);
  Mask valid(g, 1);
  for (int k = 0; k < 12; k++)
    for (int j = 0; j < 12; j++)
      for (int i = 0; i < 12; i++)
      {
        const float ramp = 10.0f * i;
        fixed.At(i, j, k) = i < 6 ? ramp : 0;  // flat for i >= 7 (degenerate patches)
        // a = 1 for j < 6; a = 3 (out of [0.5, 1.5]) for j >= 6; the HU test fires for k >= 8.
        warped.At(i, j, k) = (j < 6 ? 1.0f : 3.0f) * fixed.At(i, j, k) + (k >= 8 ? 500.0f : 0.0f);
      }
  valid.At(0, 0, 0) = 0;
  const auto reasons = DiscMaskReasons(fixed, warped, valid, {{1, 1, 1}}, 100, 0.5, 1.5);
  EXPECT_EQ(reasons.At(0, 0, 0), MaskReason_NotValid);
  EXPECT_EQ(reasons.At(3, 3, 3), 0);
  EXPECT_EQ(reasons.At(3, 9, 3), MaskReason_AOutOfRange);
  EXPECT_EQ(reasons.At(3, 3, 10), MaskReason_HuDifference);
  EXPECT_EQ(reasons.At(9, 3, 3), MaskReason_Degenerate);
  EXPECT_EQ(reasons.At(9, 3, 10), MaskReason_Degenerate | MaskReason_HuDifference);
  const MaskCensus c = CountMaskReasons(reasons, valid);
  EXPECT_EQ(c.valid, g.VoxelCount() - 1);
  EXPECT_GT(c.degenerate, 0u);
  EXPECT_GT(c.onlyAOutOfRange, 0u);
  EXPECT_EQ(c.masked, c.valid - [&] {
    size_t kept = 0;
    for (size_t v = 0; v < reasons.voxels.size(); v++)
    {
      kept += reasons.voxels[v] == 0;
    }
    return kept;
  }());
}
