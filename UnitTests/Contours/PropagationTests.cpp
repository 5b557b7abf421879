// Label warping and structure propagation through x -> R(x + u(x)): known translations move
// shapes by exactly their amount, grids of other resolutions keep volumes, and both label methods
// agree with the analytic answer.
#include "ContourExtraction.h"
#include "ContourRasterizer.h"
#include "LabelWarp.h"
#include "RegionClipping.h"
#include "StructurePropagation.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    Geometry CtGrid()
    {
      Geometry g;
      g.size = {{40, 40, 16}};
      g.spacing = {{1.0, 1.0, 2.0}};
      g.origin = {{-20, -20, -16}};
      return g;
    }

    Geometry CbctGrid()
    {
      Geometry g;
      g.size = {{50, 44, 24}};
      g.spacing = {{0.7, 0.8, 1.25}};
      g.origin = {{-17, -18, -14}};
      return g;
    }

    // A ball of `radius` mm about `centre` on `grid`.
    Mask Ball(const Geometry& grid, const Vec3& centre, double radius)
    {
      Mask mask(grid, 0);
      for (int k = 0; k < grid.size[2]; k++)
      {
        for (int j = 0; j < grid.size[1]; j++)
        {
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 p = grid.IndexToPoint({{double(i), double(j), double(k)}});
            const double d2 = (p[0] - centre[0]) * (p[0] - centre[0]) + (p[1] - centre[1]) * (p[1] - centre[1]) +
                              (p[2] - centre[2]) * (p[2] - centre[2]);
            mask.At(i, j, k) = d2 <= radius * radius ? 1 : 0;
          }
        }
      }
      return mask;
    }

    double VolumeMm3(const Mask& mask)
    {
      size_t count = 0;
      for (uint8_t v : mask.voxels)
      {
        count += v != 0;
      }
      const Vec3& s = mask.geometry.spacing;
      return static_cast<double>(count) * s[0] * s[1] * s[2];
    }

    double Dice(const Mask& a, const Mask& b)
    {
      size_t both = 0, sum = 0;
      for (size_t i = 0; i < a.voxels.size(); i++)
      {
        both += a.voxels[i] && b.voxels[i];
        sum += (a.voxels[i] != 0) + (b.voxels[i] != 0);
      }
      return 2.0 * static_cast<double>(both) / static_cast<double>(sum);
    }

    DisplacementField Uniform(const Geometry& grid, const Vec3& u)
    {
      DisplacementField field(grid);
      for (int a = 0; a < 3; a++)
      {
        field.axis[a].assign(grid.VoxelCount(), static_cast<float>(u[a]));
      }
      return field;
    }

    RigidTransform Translation(const Vec3& t)
    {
      RigidTransform rigid;
      rigid.translation = t;
      return rigid;
    }
  }

  TEST(LabelWarp, IdentityOnTheSameGridKeepsTheLabel)
  {
    const Mask ball = Ball(CtGrid(), {{1, 2, 0}}, 7);
    const DisplacementField zero(CtGrid());
    EXPECT_EQ(ball.voxels, WarpLabel(ball, zero, RigidTransform(), LabelWarpMethod::Nearest).voxels);
    EXPECT_EQ(ball.voxels, WarpLabel(ball, zero, RigidTransform(), LabelWarpMethod::SignedDistance).voxels);
  }

  TEST(LabelWarp, RigidAndFieldShiftsAddUp)
  {
    // The CBCT point x looks up the CT at x + u + t, so a CT ball at c shows at c - u - t.
    const Vec3 centre{{2, -1, 1}};
    const Vec3 u{{1.5, 0, -2}};
    const Vec3 t{{-3, 2.5, 4}};
    const Mask ct = Ball(CtGrid(), centre, 8);
    const Mask expected = Ball(CbctGrid(), {{centre[0] - u[0] - t[0], centre[1] - u[1] - t[1], centre[2] - u[2] - t[2]}}, 8);
    for (auto method : {LabelWarpMethod::Nearest, LabelWarpMethod::SignedDistance})
    {
      const Mask warped = WarpLabel(ct, Uniform(CbctGrid(), u), Translation(t), method);
      EXPECT_GT(Dice(expected, warped), method == LabelWarpMethod::Nearest ? 0.9 : 0.93);
      EXPECT_NEAR(VolumeMm3(expected), VolumeMm3(warped), 0.08 * VolumeMm3(expected));
    }
  }

  TEST(LabelWarp, FollowsARotation)
  {
    // R turns CBCT points by +90 degrees about z: the CT ball at (6, 0, 2) shows at (0, -6, 2).
    RigidTransform rigid;
    rigid.matrix = {{{{0, -1, 0}}, {{1, 0, 0}}, {{0, 0, 1}}}};
    const Mask ct = Ball(CtGrid(), {{6, 0, 2}}, 6);
    const Mask expected = Ball(CbctGrid(), {{0, -6, 2}}, 6);
    const Mask warped = WarpLabel(ct, DisplacementField(CbctGrid()), rigid, LabelWarpMethod::SignedDistance);
    EXPECT_GT(Dice(expected, warped), 0.9);
  }

  TEST(LabelWarp, ACbctSeeingPartOfTheStructureGetsThatPart)
  {
    // A small field of view inside and across a large ball: only the part it sees is computed.
    const Mask ct = Ball(CtGrid(), {{0, 0, 0}}, 12);
    Geometry inside;
    inside.size = {{8, 8, 6}};
    inside.origin = {{-4, -4, -3}};
    Geometry across = inside;
    across.size = {{16, 20, 10}};
    across.origin = {{4, -10, -5}};
    for (const Geometry& fov : {inside, across})
    {
      const Mask expected = Ball(fov, {{0, 0, 0}}, 12);
      const Mask warped = WarpLabel(ct, DisplacementField(fov), RigidTransform(), LabelWarpMethod::SignedDistance);
      EXPECT_GT(Dice(expected, warped), 0.97);
    }
  }

  TEST(LabelWarp, SignedDistanceNeitherGrowsNorShrinksOnAFinerGrid)
  {
    // A box of whole CT voxels; on a grid twice as fine its iso-surface lies half-way between
    // inside and outside CT voxel centres, so the volume is the CT voxel volume.
    Geometry ct = CtGrid();
    Mask box(ct, 0);
    for (int k = 5; k < 11; k++)
    {
      for (int j = 12; j < 28; j++)
      {
        for (int i = 10; i < 30; i++)
        {
          box.At(i, j, k) = 1;
        }
      }
    }
    Geometry fine = ct;
    fine.size = {{80, 80, 32}};
    fine.spacing = {{0.5, 0.5, 1.0}};
    fine.origin = {{-20.25, -20.25, -16.5}};
    const Mask warped = WarpLabel(box, DisplacementField(fine), RigidTransform(), LabelWarpMethod::SignedDistance);
    EXPECT_NEAR(VolumeMm3(box), VolumeMm3(warped), 0.03 * VolumeMm3(box));
  }

  TEST(StructurePropagation, MovesContoursByTheMappingAndKeepsTheRoi)
  {
    const Geometry ct = CtGrid();
    Structure structure;
    structure.number = 4;
    structure.name = "Bladder";
    structure.color = {{10, 20, 30}};
    structure.interpretedType = "ORGAN";
    structure.generationAlgorithm = "MANUAL";
    structure.contours = ExtractContours(Ball(ct, {{0, 0, 0}}, 9));

    const Vec3 u{{0, 2, 0}};
    const Vec3 t{{3, 0, 1}};
    const Structure moved = PropagateStructure(structure, ct, Uniform(CbctGrid(), u), Translation(t));
    EXPECT_EQ(4, moved.number);
    EXPECT_EQ("Bladder", moved.name);
    EXPECT_EQ(structure.color, moved.color);
    EXPECT_EQ("ORGAN", moved.interpretedType);
    EXPECT_EQ("AUTOMATIC", moved.generationAlgorithm);
    ASSERT_FALSE(moved.contours.empty());

    const Mask propagated = RasterizeContours(moved.contours, CbctGrid());
    const Mask expected = Ball(CbctGrid(), {{-3, -2, -1}}, 9);
    EXPECT_GT(Dice(expected, propagated), 0.9);
    // Every contour lies on a CBCT slice.
    for (const auto& contour : moved.contours)
    {
      for (const auto& p : contour.points)
      {
        const double k = CbctGrid().PointToIndex(p)[2];
        ASSERT_NEAR(std::round(k), k, 1e-9);
      }
    }
  }

  TEST(StructurePropagation, KeepsContoursDrawnBeyondTheCtSlices)
  {
    // The CT series lost its last slices (z > 4 mm) but the ball's contours reach z = 10.
    Geometry full = CtGrid();
    Geometry truncated = full;
    truncated.size[2] = 11;  // z = -16 .. 4
    Structure structure;
    structure.contours = ExtractContours(Ball(full, {{0, 0, 4}}, 7));
    const Structure moved = PropagateStructure(structure, truncated, Uniform(CbctGrid(), {{0, 0, 0}}), RigidTransform());
    const Mask propagated = RasterizeContours(moved.contours, CbctGrid());
    EXPECT_GT(Dice(Ball(CbctGrid(), {{0, 0, 4}}, 7), propagated), 0.9);
  }

  TEST(StructurePropagation, AStructureMappedOffTheCbctHasNoContours)
  {
    Structure structure;
    structure.contours = ExtractContours(Ball(CtGrid(), {{0, 0, 0}}, 5));
    const Structure moved =
        PropagateStructure(structure, CtGrid(), Uniform(CbctGrid(), {{0, 0, 0}}), Translation({{0, 0, 200}}));
    EXPECT_TRUE(moved.contours.empty());
  }

  TEST(StructurePropagation, IsClippedToTheCbctFieldOfView)
  {
    // A CBCT that reconstructed a cylinder of radius 10 mm about the z axis, on slices z <= 8 mm
    // only; a ball of radius 9 mm centred 6 mm off the axis reaches beyond both.
    const Geometry cbct = CbctGrid();
    Mask fov(cbct, 0);
    for (int k = 0; k < cbct.size[2]; k++)
    {
      for (int j = 0; j < cbct.size[1]; j++)
      {
        for (int i = 0; i < cbct.size[0]; i++)
        {
          const Vec3 p = cbct.IndexToPoint({{double(i), double(j), double(k)}});
          fov.At(i, j, k) = std::hypot(p[0], p[1]) <= 10 && p[2] <= 8 ? 1 : 0;
        }
      }
    }
    Structure structure;
    structure.name = "Lung";
    structure.contours = ExtractContours(Ball(CtGrid(), {{6, 0, 2}}, 9));
    const DisplacementField identity = Uniform(cbct, {{0, 0, 0}});

    PropagationReport unclipped;
    const Structure whole = PropagateStructure(structure, CtGrid(), identity, RigidTransform(), PropagationOptions(),
                                               &unclipped);
    EXPECT_EQ(unclipped.voxelsPropagated, unclipped.voxelsKept);
    EXPECT_GT(ShareOfPointsOutside(whole.contours, fov), 0.2);

    const Mask clipRegion = ErodeInPlane(fov);
    PropagationOptions options;
    options.clipRegion = &clipRegion;
    PropagationReport report;
    const Structure clipped = PropagateStructure(structure, CtGrid(), identity, RigidTransform(), options, &report);
    ASSERT_FALSE(clipped.contours.empty());
    EXPECT_LE(ShareOfPointsOutside(clipped.contours, fov), 0.02);
    EXPECT_EQ(unclipped.voxelsPropagated, report.voxelsPropagated);
    // The kept share is the ball's part inside the cylinder and below 8 mm (less the eroded rim).
    const Mask ball = Ball(cbct, {{6, 0, 2}}, 9);
    size_t inside = 0, all = 0;
    for (size_t p = 0; p < ball.voxels.size(); p++)
    {
      all += ball.voxels[p];
      inside += ball.voxels[p] && fov.voxels[p];
    }
    const double expected = static_cast<double>(inside) / static_cast<double>(all);
    EXPECT_LT(report.ShareKept(), expected + 0.02);
    EXPECT_GT(report.ShareKept(), expected - 0.12);
    EXPECT_LT(report.ShareKept(), 0.9);
    for (const auto& contour : clipped.contours)
    {
      for (const auto& p : contour.points)
      {
        ASSERT_LE(cbct.PointToIndex(p)[2], cbct.PointToIndex({{0, 0, 8}})[2] + 1e-9);
      }
    }
  }

  TEST(RegionClipping, ErodesInPlaneAndCountsWhatIsCut)
  {
    Geometry g;
    g.size = {{6, 5, 2}};
    Mask region(g, 1);
    const Mask eroded = ErodeInPlane(region);
    EXPECT_EQ(0, eroded.At(0, 2, 0));  // slice border
    EXPECT_EQ(1, eroded.At(2, 2, 1));
    EXPECT_EQ(0, eroded.At(5, 4, 1));
    Mask label(g, 1);
    const ClipCount count = ClipLabel(label, eroded);
    EXPECT_EQ(g.VoxelCount(), count.before);
    EXPECT_EQ(2u * 4 * 3, count.after);
    PlanarContour contour;
    contour.points = {{{2, 2, 0}}, {{0, 2, 0}}, {{2, 2, 7}}, {{2.4, 2.6, 1}}};
    EXPECT_DOUBLE_EQ(0.5, ShareOfPointsOutside({contour}, eroded));  // on the border, beyond the slices
  }
}
