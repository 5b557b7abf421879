// The job's before / after similarity: the CT through the rigid transform and the deformed CT,
// each against the CBCT, on the valid region only.
#include "CaseSimilarity.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    // A 30 mm ball of 200 HU in air, centred at `centre` (LPS mm), on a grid of `width` x
    // `width` x 24 voxels of 80 / width mm in-plane and 2 mm slices.
    Image Ball(const Vec3& centre, int width = 40)
    {
      Geometry g;
      g.size = {{width, width, 24}};
      g.spacing = {{80.0 / width, 80.0 / width, 2}};
      g.origin = {{-40 + 40.0 / width, -40 + 40.0 / width, -23}};
      Image image(g, -1000.0f);
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
          {
            const Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
            const double r = std::hypot(p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]);
            image.At(i, j, k) = r < 15 ? 200.0f : -1000.0f;
          }
      return image;
    }
  }

  TEST(MeasureCaseSimilarity, ScoresTheRigidAndTheDeformedCtAgainstTheCbctOnTheValidRegion)
  {
    const Image cbct = Ball({{0, 0, 0}});
    const Image ct = Ball({{0, 0, 0}});
    CaseResult result;
    result.rigid.transform.translation = {{8, 0, 0}};  // a rigid stage 8 mm off: the ball moves
    result.deformedCt = cbct;                          // the deformable stage put it back exactly
    result.valid = Mask(cbct.geometry, 0);
    for (int k = 2; k < 22; k++)
      for (int j = 4; j < 36; j++)
        for (int i = 4; i < 36; i++)
          result.valid.At(i, j, k) = 1;
    const CaseSimilarity s = MeasureCaseSimilarity(ct, cbct, result);
    EXPECT_DOUBLE_EQ(1.0, s.deformed.nmi);
    EXPECT_DOUBLE_EQ(0.0, s.deformed.edgeRmse);
    EXPECT_LT(s.rigid.nmi, 0.8);
    EXPECT_GT(s.rigid.edgeRmse, 0.05);  // the ball's surface, 4 voxels apart
    EXPECT_LT(s.rigid.edgeRmse, 0.5);
  }

  TEST(MeasureCaseSimilarity, WideSlicesAreMeasuredOnBlockMeansWithTheSameVerdict)
  {
    // 600 voxels across: measured on 3 x 3 in-plane blocks (0.4 mm voxels), as a 512-wide CBCT is.
    const Image cbct = Ball({{0, 0, 0}}, 600);
    const Image ct = Ball({{0, 0, 0}}, 600);
    CaseResult result;
    result.rigid.transform.translation = {{8, 0, 0}};
    result.deformedCt = cbct;
    result.valid = Mask(cbct.geometry, 1);
    const CaseSimilarity s = MeasureCaseSimilarity(ct, cbct, result);
    EXPECT_DOUBLE_EQ(1.0, s.deformed.nmi);
    EXPECT_DOUBLE_EQ(0.0, s.deformed.edgeRmse);
    EXPECT_LT(s.rigid.nmi, 0.8);
    EXPECT_GT(s.rigid.edgeRmse, 0.01);
  }
}
