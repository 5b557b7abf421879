// The rigid stage's summaries: quantiles against a full sort of the same voxels, the
// intensity-weighted centroid, and a box read in place as its crop would be.
#include "ImageStatistics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace disc
{
  namespace
  {
    Geometry Grid()
    {
      Geometry g;
      g.size = {{40, 30, 20}};  // under a million voxels: every one is sampled
      g.spacing = {{1, 1, 2}};
      g.origin = {{-5, 7, 100}};
      return g;
    }

    float SortedAt(std::vector<float> values, double q)
    {
      std::sort(values.begin(), values.end());
      return values[static_cast<size_t>(q * static_cast<double>(values.size() - 1))];
    }
  }

  TEST(ImageStatistics, QuantilesAreThoseOfTheSortedVoxels)
  {
    std::mt19937 random(3);
    std::normal_distribution<float> hu(0.0f, 300.0f);
    Image image(Grid(), 0.0f);
    Mask mask(Grid(), 0);
    std::vector<float> all, inMask;
    for (size_t v = 0; v < image.voxels.size(); v++)
    {
      image.voxels[v] = hu(random);
      mask.voxels[v] = v % 3 == 0 ? 1 : 0;
      all.push_back(image.voxels[v]);
      if (mask.voxels[v])
      {
        inMask.push_back(image.voxels[v]);
      }
    }
    for (const auto& [low, high] : {std::pair{0.005, 0.995}, std::pair{0.25, 0.75}, std::pair{0.5, 0.5}})
    {
      const auto plain = IntensityQuantiles(image, WholeBox(image.geometry), nullptr, low, high);
      EXPECT_EQ(plain[0], SortedAt(all, low));
      EXPECT_EQ(plain[1], SortedAt(all, high));
      const auto masked = IntensityQuantiles(image, WholeBox(image.geometry), &mask, low, high);
      EXPECT_EQ(masked[0], SortedAt(inMask, low));
      EXPECT_EQ(masked[1], SortedAt(inMask, high));
    }
  }

  TEST(ImageStatistics, CentroidWeighsByClampedIntensity)
  {
    Image image(Grid(), -1000.0f);  // air: no weight
    image.At(10, 5, 4) = 100.0f;     // weight 1100 (clamped to high - low)
    image.At(30, 5, 4) = 2000.0f;    // bone: no more than the first
    image.At(20, 25, 14) = -450.0f;  // weight 550
    const Vec3 c = WeightedCentroid(image, WholeBox(Grid()), nullptr, -1000.0f, 100.0f);
    const Vec3 expected =
      Grid().IndexToPoint({{(1100 * 10 + 1100 * 30 + 550 * 20) / 2750.0, (1100 * 5 * 2 + 550 * 25) / 2750.0,
                            (1100 * 4 * 2 + 550 * 14) / 2750.0}});
    for (int a = 0; a < 3; a++)
    {
      EXPECT_NEAR(c[a], expected[a], 1e-9);
    }
    const Vec3 centre = WeightedCentroid(Image(Grid(), -1000.0f), WholeBox(Grid()), nullptr, -1000.0f, 100.0f);
    EXPECT_EQ(centre, GridCentre(Grid()));  // nothing to weigh: the grid's centre
  }

  TEST(ImageStatistics, ABoxReadsAsItsCrop)
  {
    std::mt19937 random(5);
    std::uniform_real_distribution<float> hu(-1000.0f, 1500.0f);
    Image image(Grid(), 0.0f);
    for (float& v : image.voxels)
    {
      v = hu(random);
    }
    const IndexBox box{{{3, 2, 1}}, {{31, 27, 17}}};
    const Image crop = Crop(image, box);
    Mask mask(crop.geometry, 0);
    for (size_t v = 0; v < mask.voxels.size(); v++)
    {
      mask.voxels[v] = v % 7 < 4 ? 1 : 0;
    }
    EXPECT_EQ(IntensityQuantiles(image, box, &mask, 0.1, 0.9),
              IntensityQuantiles(crop, WholeBox(crop.geometry), &mask, 0.1, 0.9));
    EXPECT_EQ(WeightedCentroid(image, box, &mask, -500.0f, 800.0f),
              WeightedCentroid(crop, WholeBox(crop.geometry), &mask, -500.0f, 800.0f));
  }
}
