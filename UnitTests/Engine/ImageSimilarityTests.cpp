// NMI and the edge-map RMSE on cases small enough to work out by hand.
#include "Exception.h"
#include "ImageSimilarity.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    Geometry Row(int n)
    {
      Geometry g;
      g.size = {{n, 1, 1}};
      return g;
    }

    Image Values(std::initializer_list<float> values)
    {
      Image image(Row(static_cast<int>(values.size())));
      image.voxels.assign(values);
      return image;
    }

    Mask Bits(std::initializer_list<uint8_t> bits)
    {
      Mask mask(Row(static_cast<int>(bits.size())));
      mask.voxels.assign(bits);
      return mask;
    }

    double H(std::initializer_list<double> p)  // entropy, nats
    {
      double h = 0;
      for (double v : p)
      {
        h -= v * std::log(v);
      }
      return h;
    }
  }

  TEST(NormalisedMutualInformation, IsOneForAOneToOneMappingAndZeroForIndependentImages)
  {
    const Mask all = Bits({1, 1, 1, 1});
    const Image a = Values({-500, -500, 500, 500});
    EXPECT_DOUBLE_EQ(1.0, NormalisedMutualInformation(a, a, all));
    EXPECT_DOUBLE_EQ(1.0, NormalisedMutualInformation(a, Values({700, 700, -300, -300}), all));  // inverted
    // Every pair of (a, b) bins equally often: p(a, b) = p(a) p(b), no information shared.
    EXPECT_NEAR(0.0, NormalisedMutualInformation(a, Values({-500, 500, -500, 500}), all), 1e-15);
  }

  TEST(NormalisedMutualInformation, MatchesTheHandComputedValue)
  {
    // a: half low, half high; b: one voxel of four low. Joint: p(lo_a, lo_b) = 1/4,
    // p(lo_a, hi_b) = 1/4, p(hi_a, hi_b) = 1/2.
    const Image a = Values({-500, -500, 500, 500});
    const Image b = Values({-500, 500, 500, 500});
    const double ha = H({0.5, 0.5}), hb = H({0.25, 0.75}), hab = H({0.25, 0.25, 0.5});
    EXPECT_NEAR(2 * (ha + hb - hab) / (ha + hb), NormalisedMutualInformation(a, b, Bits({1, 1, 1, 1})), 1e-12);
    EXPECT_NEAR(0.3437, NormalisedMutualInformation(a, b, Bits({1, 1, 1, 1})), 1e-4);
  }

  TEST(NormalisedMutualInformation, CountsOnlyTheRegionAndIsUndefinedWithoutInformation)
  {
    const Image a = Values({-500, -500, 500, 500, 500});
    const Image b = Values({-500, -500, 500, 500, -500});  // the last voxel breaks the mapping, outside the region
    EXPECT_DOUBLE_EQ(1.0, NormalisedMutualInformation(a, b, Bits({1, 1, 1, 1, 0})));
    EXPECT_LT(NormalisedMutualInformation(a, b, Bits({1, 1, 1, 1, 1})), 1.0);
    EXPECT_TRUE(std::isnan(NormalisedMutualInformation(a, b, Bits({0, 0, 0, 0, 0}))));
    EXPECT_TRUE(std::isnan(NormalisedMutualInformation(a, b, Bits({1, 1, 0, 0, 0}))));  // both constant there
    EXPECT_THROW(NormalisedMutualInformation(a, Values({1, 2}), Bits({1, 1})), Exception);
  }

  TEST(EdgeMapRmse, IsTheRootOfTheShareOfRegionVoxelsWhereTheMapsDisagree)
  {
    const Mask a = Bits({1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1});
    const Mask b = Bits({1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    const Mask region = Bits({1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0});  // the last disagreement is outside
    EXPECT_DOUBLE_EQ(std::sqrt(0.1), EdgeMapRmse(a, b, region));
    EXPECT_DOUBLE_EQ(0.0, EdgeMapRmse(a, a, region));
    EXPECT_TRUE(std::isnan(EdgeMapRmse(a, b, Bits({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}))));
    EXPECT_THROW(EdgeMapRmse(a, Bits({1}), region), Exception);
  }
}
