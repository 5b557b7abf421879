// In-plane block reduction: the grid of the blocks, their means (a padded block stays padding)
// and the all-set rule for masks.
#include "InPlaneBlocks.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    Geometry Grid()
    {
      Geometry g;
      g.size = {{5, 4, 2}};  // a 5th column and nothing else dropped by blocks of 2
      g.spacing = {{0.5, 0.5, 3}};
      g.origin = {{10, 20, 30}};
      return g;
    }
  }

  TEST(InPlaneBlocks, BlockCentresFormTheNewGrid)
  {
    const Geometry g = InPlaneBlockGeometry(Grid(), 2);
    EXPECT_EQ(g.size, (std::array<int, 3>{{2, 2, 2}}));
    EXPECT_DOUBLE_EQ(g.spacing[0], 1.0);
    EXPECT_DOUBLE_EQ(g.spacing[2], 3.0);
    EXPECT_DOUBLE_EQ(g.origin[0], 10.25);
    EXPECT_DOUBLE_EQ(g.origin[1], 20.25);
    EXPECT_DOUBLE_EQ(g.origin[2], 30.0);
  }

  TEST(InPlaneBlocks, MeansKeepPaddedBlocksAsPadding)
  {
    Image image(Grid(), 0.0f);
    for (size_t v = 0; v < image.voxels.size(); v++)
    {
      image.voxels[v] = static_cast<float>(v % 5);  // the column index
    }
    image.At(2, 2, 1) = -1000;
    const Image plain = InPlaneBlockMeans(image, 2);
    EXPECT_FLOAT_EQ(plain.At(0, 0, 0), 0.5f);
    EXPECT_FLOAT_EQ(plain.At(1, 0, 0), 2.5f);
    EXPECT_FLOAT_EQ(plain.At(1, 1, 1), (-1000.0f + 3 + 2 + 3) / 4);
    const Image padded = InPlaneBlockMeans(image, 2, -1000.0f);
    EXPECT_FLOAT_EQ(padded.At(1, 1, 1), -1000.0f);
    EXPECT_FLOAT_EQ(padded.At(1, 0, 1), 2.5f);
  }

  TEST(InPlaneBlocks, AMaskBlockIsSetOnlyWhereAllItsVoxelsAre)
  {
    Mask mask(Grid(), 1);
    mask.At(0, 3, 0) = 0;
    const Mask blocks = InPlaneBlocksAllSet(mask, 2);
    EXPECT_EQ(blocks.At(0, 1, 0), 0);
    EXPECT_EQ(blocks.At(1, 1, 0), 1);
    EXPECT_EQ(blocks.At(0, 1, 1), 1);
  }
}
