// The CBCT's smooth shading flattened before the deformable stage: the variation of CT - CBCT
// over soft tissue goes, its mean (dHU) stays, and bone edges that do not match do not pull it.
#include "ShadingFlattening.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    struct ShadedPair
    {
      Image ct, cbct;
      Mask valid;
    };

    constexpr float kOffset = -60.0f;  // the CBCT's global offset: dHU = 60

    // The CBCT's shading: a cupping of 150 HU from the centre to the edge of a 150 mm body.
    float Cupping(double x, double y)
    {
      return static_cast<float>(-150.0 * (1.0 - (x * x + y * y) / (75.0 * 75.0)));
    }

    // Soft tissue of two kinds in slabs, a bone bar that sits 4 mm further in the CBCT (a
    // mismatch of 1000 HU over 4 mm), the CBCT = the CT + cupping + offset.
    ShadedPair MakePair()
    {
      Geometry g;
      g.size = {{80, 80, 12}};
      g.spacing = {{2.0, 2.0, 2.5}};
      g.origin = {{-79.0, -79.0, 0.0}};
      ShadedPair pair{Image(g, -1000.0f), Image(g, -1000.0f), Mask(g, 0)};
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
          {
            const double x = g.origin[0] + i * g.spacing[0], y = g.origin[1] + j * g.spacing[1];
            if (x * x + y * y > 75.0 * 75.0)
              continue;
            const size_t v = g.Index(i, j, k);
            const float tissue = (i / 8) % 2 ? 40.0f : -90.0f;
            pair.ct.voxels[v] = std::abs(y) < 6 && x > 0 && x < 30 ? 1000.0f : tissue;
            const float anatomy = std::abs(y - 4) < 6 && x > 0 && x < 30 ? 1000.0f : tissue;
            pair.cbct.voxels[v] = anatomy + Cupping(x, y) + kOffset;
            pair.valid.voxels[v] = 1;
          }
      return pair;
    }

    // Mean and standard deviation of CT - image over the valid soft tissue of both images within
    // `radius` mm of the body's axis.
    std::pair<double, double> DifferenceStatistics(const ShadedPair& pair, const Image& image, double radius = 75)
    {
      const Geometry& g = pair.ct.geometry;
      double sum = 0, squares = 0;
      int count = 0;
      for (size_t v = 0; v < g.VoxelCount(); v++)
      {
        const double d = pair.ct.voxels[v] - image.voxels[v];
        const int i = static_cast<int>(v % g.size[0]), j = static_cast<int>(v / g.size[0] % g.size[1]);
        const double x = g.origin[0] + i * g.spacing[0], y = g.origin[1] + j * g.spacing[1];
        if (pair.valid.voxels[v] && std::abs(pair.ct.voxels[v]) < 200 && std::abs(d) < 500 &&
            x * x + y * y <= radius * radius)
        {
          sum += d;
          squares += d * d;
          count++;
        }
      }
      const double mean = sum / count;
      return {mean, std::sqrt(squares / count - mean * mean)};
    }
  }

  TEST(ShadingFlattening, ZeroSigmaLeavesTheCbctAsItIs)
  {
    const ShadedPair pair = MakePair();
    EXPECT_EQ(FlattenShading(pair.cbct, pair.ct, pair.valid, 0).voxels, pair.cbct.voxels);
  }

  TEST(ShadingFlattening, RemovesTheCuppingAndKeepsTheGlobalOffset)
  {
    const ShadedPair pair = MakePair();
    const auto [meanBefore, spreadBefore] = DifferenceStatistics(pair, pair.cbct);
    const Image flattened = FlattenShading(pair.cbct, pair.ct, pair.valid, 20.0);
    const auto [meanAfter, spreadAfter] = DifferenceStatistics(pair, flattened);
    const double innerBefore = DifferenceStatistics(pair, pair.cbct, 55).second;
    const double innerAfter = DifferenceStatistics(pair, flattened, 55).second;
    // The cupping spreads CT - CBCT by about 42 HU over the soft tissue (22 HU within 55 mm of
    // the axis); what is left is mostly within a sigma of the body's edge, where the Gaussian
    // sees one side only (measured: 12 HU, 2.3 HU within 55 mm).
    EXPECT_GT(spreadBefore, 35.0);
    EXPECT_LT(spreadAfter, 0.35 * spreadBefore);
    EXPECT_LT(innerAfter, 0.2 * innerBefore);
    // dHU (and with it HU0) is what it was, within a few HU.
    EXPECT_NEAR(meanAfter, meanBefore, 5.0);
  }

  TEST(ShadingFlattening, AMisalignedBoneDoesNotPullTheEstimateAndTheOutsideStays)
  {
    const ShadedPair pair = MakePair();
    const Image flattened = FlattenShading(pair.cbct, pair.ct, pair.valid, 20.0);
    const double meanAfter = DifferenceStatistics(pair, flattened).first;
    const Geometry& g = pair.ct.geometry;
    for (size_t v = 0; v < g.VoxelCount(); v++)
    {
      if (!pair.valid.voxels[v])
      {
        ASSERT_EQ(flattened.voxels[v], pair.cbct.voxels[v]);
      }
    }
    // Soft tissue beside the bar, where the CBCT's bone lies 1000 HU above the CT over 4 mm:
    // were those voxels in the estimate they would pull it by about 100 HU here.
    const int k = 6;
    for (int j : {33, 34, 47, 48})  // y = -13, -11, 15, 17 mm
      for (int i = 42; i < 52; i++)  // x = 5 .. 23 mm
      {
        const size_t v = g.Index(i, j, k);
        EXPECT_NEAR(pair.ct.voxels[v] - flattened.voxels[v], meanAfter, 15.0) << i << ", " << j;
      }
    // The mismatch itself stays: CT - CBCT is about -1000 HU where only the CBCT has bone.
    const size_t inCbctBar = g.Index(45, 43, k);  // x = 11 mm, y = 7 mm
    EXPECT_NEAR(pair.ct.voxels[inCbctBar] - flattened.voxels[inCbctBar], meanAfter - 960.0, 30.0);
  }
}
