// The soft-tissue comparison that decides between the rigid result and the delivered alignment:
// a set-up error (everything moved) is won by the transform that undoes it; organs that stayed
// while the bone moved are won by the delivered alignment, although the bone transform aligns
// the bone exactly.
#include "Phantom.h"
#include "RegisterCase.h"
#include "SoftTissueMatch.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    constexpr float kPadding = -1100.0f;

    // An abdomen: an elliptic body of fat in air, organs (soft-tissue blobs and a gas pocket) at
    // `organShift`, a vertebral column (bone) at `boneShift`; patient coordinates, mm.
    float Abdomen(const Vec3& p, const Vec3& organShift, const Vec3& boneShift)
    {
      const double bx = p[0] - boneShift[0], by = p[1] - boneShift[1] - 45.0;
      if (bx * bx + by * by < 15.0 * 15.0)
      {
        return 700.0f;
      }
      const double x = p[0] - organShift[0], y = p[1] - organShift[1], z = p[2] - organShift[2];
      const struct
      {
        double x, y, z, r;
        float hu;
      } organs[] = {{-35, -10, 0, 22, 40}, {30, -20, -10, 18, 60}, {5, 20, 12, 14, -1000}, {0, -45, 8, 16, 30},
                    {40, 25, -15, 12, 50}};
      for (const auto& o : organs)
      {
        if ((x - o.x) * (x - o.x) + (y - o.y) * (y - o.y) + (z - o.z) * (z - o.z) < o.r * o.r)
        {
          return o.hu;
        }
      }
      const double ex = p[0] / 110.0, ey = p[1] / 80.0;
      return ex * ex + ey * ey < 1.0 ? -100.0f : -1000.0f;
    }

    Image Sample(const Geometry& grid, const Vec3& organShift, const Vec3& boneShift, float gain = 1, float offset = 0)
    {
      Image image(grid);
      for (int k = 0; k < grid.size[2]; k++)
        for (int j = 0; j < grid.size[1]; j++)
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 p = grid.IndexToPoint({{double(i), double(j), double(k)}});
            image.At(i, j, k) = gain * Abdomen(p, organShift, boneShift) + offset;
          }
      return image;
    }

    RigidTransform Translation(const Vec3& t)
    {
      RigidTransform transform;
      transform.translation = t;
      return transform;
    }

    struct Images
    {
      Image ct, cbct;
      Mask region;
    };

    // CT on a 2 mm grid, the CBCT on a 1 mm in-plane grid with its own gain and offset (CBCT HU).
    Images Make(const Vec3& ctOrgans, const Vec3& ctBone)
    {
      Geometry ctGrid = CubeGrid(128, 2.0, {{-127, -127, -40}}, kIdentity);
      ctGrid.size[2] = 40;
      Geometry cbctGrid = CubeGrid(200, 1.0, {{-99.5, -99.5, -30}}, kIdentity);
      cbctGrid.size[2] = 24;
      cbctGrid.spacing[2] = 2.5;
      Images images{Sample(ctGrid, ctOrgans, ctBone), Sample(cbctGrid, {{0, 0, 0}}, {{0, 0, 0}}, 0.9f, -80.0f),
                    Mask(cbctGrid, 1)};
      // A field of view of 95 mm radius, padded with kPadding beyond.
      for (int k = 0; k < cbctGrid.size[2]; k++)
        for (int j = 0; j < cbctGrid.size[1]; j++)
          for (int i = 0; i < cbctGrid.size[0]; i++)
          {
            const Vec3 p = cbctGrid.IndexToPoint({{double(i), double(j), double(k)}});
            if (p[0] * p[0] + p[1] * p[1] > 95.0 * 95.0)
            {
              images.cbct.At(i, j, k) = kPadding;
              images.region.At(i, j, k) = 0;
            }
          }
      return images;
    }
  }

  TEST(SoftTissueMatch, ASetUpErrorIsWonByTheTransformThatUndoesIt)
  {
    const Vec3 setUp{{6, -4, 5}};  // the CT sees the patient here: CBCT point p is CT point p + setUp
    const Images images = Make(setUp, setUp);
    const SoftTissueComparison c = CompareSoftTissueMatch(images.ct, images.cbct, images.region, Translation(setUp));
    ASSERT_GT(c.points, 1000u);
    EXPECT_GT(c.rigid, c.delivered + 0.05) << c.rigid << " vs " << c.delivered;
  }

  TEST(SoftTissueMatch, OrgansThatStayedAreWonByTheDeliveredAlignment)
  {
    const Vec3 bone{{0, 0, 12}};  // the bone alone moved, by 12 mm along the slices
    const Images images = Make({{0, 0, 0}}, bone);
    const SoftTissueComparison c = CompareSoftTissueMatch(images.ct, images.cbct, images.region, Translation(bone));
    ASSERT_GT(c.points, 1000u);
    EXPECT_GT(c.delivered, c.rigid + 0.05) << c.delivered << " vs " << c.rigid;
    EXPECT_GT(c.delivered, 0.5);  // the organs match as delivered
  }

  TEST(SoftTissueMatch, NothingToScoreIsNotANumber)
  {
    const Images images = Make({{0, 0, 0}}, {{0, 0, 0}});
    const SoftTissueComparison c =
      CompareSoftTissueMatch(images.ct, images.cbct, images.region, Translation({{0, 0, 500}}));
    EXPECT_EQ(0u, c.points);
    EXPECT_TRUE(std::isnan(c.delivered) && std::isnan(c.rigid));
  }

  // The pipeline asks in a shared frame: whatever the rigid stage made of the moved bone, the
  // case is registered from the delivered alignment; with Rigid.KeepDelivered off, nothing is compared.
  TEST(SoftTissueMatch, ThePipelineKeepsTheDeliveredAlignmentOfOrgansThatStayed)
  {
    const Images images = Make({{0, 0, 0}}, {{0, 0, 12}});
    CaseInput input;
    input.ct = &images.ct;
    input.cbct = &images.cbct;
    input.params.device = DeviceChoice::Cpu;
    input.params.levels = 1;
    input.params.maxIterationsPerLevel = 2;
    input.params.cbctPaddingValue = kPadding;
    const CaseResult kept = RegisterCase(input, RunContext());
    EXPECT_GT(kept.softTissue.points, 1000u);
    EXPECT_GE(kept.softTissue.delivered, kept.softTissue.rigid);
    const Vec3 t = kept.rigid.transform.translation;
    EXPECT_LT(std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), 1.0) << kept.rigid.initialization;

    input.params.rigid.keepDelivered = false;
    EXPECT_EQ(0u, RegisterCase(input, RunContext()).softTissue.points);
  }
}
