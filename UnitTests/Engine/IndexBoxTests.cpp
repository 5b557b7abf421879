// Bounding boxes of masks (against a check of every voxel), crops that keep each voxel's value
// and LPS position, and pastes back.
#include "IndexBox.h"

#include <gtest/gtest.h>

#include <random>

namespace disc
{
  namespace
  {
    Geometry Grid()
    {
      Geometry g;
      g.size = {{9, 7, 5}};
      g.spacing = {{0.5, 0.75, 2}};
      g.origin = {{-10, 20, 30}};
      return g;
    }

    IndexBox EveryVoxelBox(const Mask& mask)
    {
      IndexBox box;
      box.first = mask.geometry.size;
      box.last = {{-1, -1, -1}};
      for (int k = 0; k < mask.geometry.size[2]; k++)
        for (int j = 0; j < mask.geometry.size[1]; j++)
          for (int i = 0; i < mask.geometry.size[0]; i++)
            if (mask.At(i, j, k))
            {
              const int index[3] = {i, j, k};
              for (int a = 0; a < 3; a++)
              {
                box.first[a] = std::min(box.first[a], index[a]);
                box.last[a] = std::max(box.last[a], index[a]);
              }
            }
      return box;
    }
  }

  TEST(IndexBox, BoundingBoxHoldsExactlyTheSetVoxels)
  {
    std::mt19937 random(7);
    for (int trial = 0; trial < 200; trial++)
    {
      Mask mask(Grid(), 0);
      const int count = 1 + trial % 4;  // one voxel (a corner, an edge) to a few scattered ones
      for (int n = 0; n < count; n++)
      {
        mask.voxels[std::uniform_int_distribution<size_t>(0, mask.voxels.size() - 1)(random)] = 1;
      }
      const IndexBox expected = EveryVoxelBox(mask), box = BoundingBox(mask);
      EXPECT_EQ(box.first, expected.first) << "trial " << trial;
      EXPECT_EQ(box.last, expected.last) << "trial " << trial;
    }
  }

  TEST(IndexBox, EmptyMaskBoxesTheWholeGrid)
  {
    const IndexBox box = BoundingBox(Mask(Grid(), 0));
    EXPECT_EQ(box.first, (std::array<int, 3>{{0, 0, 0}}));
    EXPECT_EQ(box.last, (std::array<int, 3>{{8, 6, 4}}));
  }

  TEST(IndexBox, CropKeepsValuesAndPositions)
  {
    Image image(Grid(), 0.0f);
    for (size_t v = 0; v < image.voxels.size(); v++)
    {
      image.voxels[v] = static_cast<float>(v);
    }
    const IndexBox box{{{2, 1, 3}}, {{6, 5, 4}}};
    const Image part = Crop(image, box);
    EXPECT_EQ(part.geometry.size, (std::array<int, 3>{{5, 5, 2}}));
    for (int k = 0; k < 2; k++)
      for (int j = 0; j < 5; j++)
        for (int i = 0; i < 5; i++)
        {
          ASSERT_EQ(part.At(i, j, k), image.At(i + 2, j + 1, k + 3));
          const Vec3 p = part.geometry.IndexToPoint({{double(i), double(j), double(k)}});
          const Vec3 q = image.geometry.IndexToPoint({{i + 2.0, j + 1.0, k + 3.0}});
          for (int a = 0; a < 3; a++)
          {
            EXPECT_NEAR(p[a], q[a], 1e-12);
          }
        }
  }

  TEST(IndexBox, PasteWritesTheBoxAndNothingElse)
  {
    Image image(Grid(), 0.0f);
    for (size_t v = 0; v < image.voxels.size(); v++)
    {
      image.voxels[v] = static_cast<float>(v);
    }
    const IndexBox box{{{1, 2, 0}}, {{7, 3, 2}}};
    Image whole(Grid(), -1.0f);
    Paste(Crop(image, box), box, whole);
    for (int k = 0; k < 5; k++)
      for (int j = 0; j < 7; j++)
        for (int i = 0; i < 9; i++)
        {
          const bool inBox = i >= 1 && i <= 7 && j >= 2 && j <= 3 && k <= 2;
          ASSERT_EQ(whole.At(i, j, k), inBox ? image.At(i, j, k) : -1.0f) << i << " " << j << " " << k;
        }
  }
}
