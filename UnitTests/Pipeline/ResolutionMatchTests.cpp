// The CT blurred to the CBCT's resolution before the forces: a Gaussian in millimetres, per axis
// of the CT's own spacing.
#include "ResolutionMatch.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    // A 0 / 1000 HU step along x at x = 0 mm, on a grid of the given spacing.
    Image StepAlongX(double spacingX)
    {
      Geometry g;
      g.size = {{81, 5, 5}};
      g.spacing = {{spacingX, 2.0, 3.0}};
      g.origin = {{-40 * spacingX, 0, 0}};
      Image image(g, 0.0f);
      for (int k = 0; k < 5; k++)
        for (int j = 0; j < 5; j++)
          for (int i = 41; i < 81; i++)
            image.voxels[g.Index(i, j, k)] = 1000.0f;
      return image;
    }
  }

  TEST(ResolutionMatch, ZeroSigmaLeavesTheCtAsItIs)
  {
    const Image ct = StepAlongX(1.0);
    EXPECT_EQ(MatchCbctResolution(ct, 0).voxels, ct.voxels);
  }

  TEST(ResolutionMatch, AStepBecomesTheGaussianEdgeOfTheSigmaInMillimetres)
  {
    for (double spacing : {0.5, 1.0})
    {
      const Image ct = StepAlongX(spacing);
      const double sigma = 2.0;
      const Image blurred = MatchCbctResolution(ct, sigma);
      const Geometry& g = ct.geometry;
      for (int i = 30; i < 52; i++)
      {
        // The step lies half-way between voxels 40 and 41; a sampled Gaussian gives the erf profile.
        const double x = (i - 40.5) * spacing;
        const double expected = 500.0 * (1.0 + std::erf(x / (sigma * std::sqrt(2.0))));
        EXPECT_NEAR(blurred.voxels[g.Index(i, 2, 2)], expected, 15.0) << "spacing " << spacing << ", i " << i;
      }
      // Across the step nothing changes along y and z.
      EXPECT_FLOAT_EQ(blurred.voxels[g.Index(45, 0, 0)], blurred.voxels[g.Index(45, 4, 4)]);
    }
  }
}
