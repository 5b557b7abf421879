#include "Phantom.h"
#include "Resampling.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};

    Geometry SmallGrid()
    {
      return CubeGrid(32, 2.0, {{-31, -31, -31}}, kIdentity);
    }
  }

  TEST(Resampling, RigidResampleUndoesThePose)
  {
    RigidTransform pose = Rotation({{0, 0.6, 0.8}}, 8);
    pose.translation = {{6, -4, 10}};
    const Geometry grid = SmallGrid();
    const Image ct = SamplePhantom(CubeGrid(44, 1.5, {{-26.25, -36.25, -22.25}}, kIdentity), {{0, 0, 0}}, pose);
    const Image expected = SamplePhantom(grid, {{0, 0, 0}}, RigidTransform());
    const Image resampled = ResampleRigid(ct, grid, pose);
    const Mask coverage = CoverageMask(ct.geometry, grid, pose);

    double error = 0;
    size_t count = 0;
    for (size_t n = 0; n < expected.voxels.size(); n++)
    {
      if (coverage.voxels[n])
      {
        error += std::abs(resampled.voxels[n] - expected.voxels[n]);
        count++;
      }
    }
    ASSERT_GT(count, expected.voxels.size() / 2);
    EXPECT_LT(error / count, 15.0);  // HU: linear interpolation of 1.5 mm-wide edges
  }

  TEST(Resampling, CoverageMaskFollowsTheCtExtent)
  {
    const Geometry grid = SmallGrid();
    RigidTransform shift;
    shift.translation = {{20, 0, 0}};  // ten voxels along x
    const Mask coverage = CoverageMask(grid, grid, shift);
    for (int i = 0; i < 32; i++)
    {
      // x + 20 mm lies within the outer boundary (index 31.5) for i <= 21.
      EXPECT_EQ(coverage.At(i, 5, 7), i <= 21 ? 1 : 0) << i;
    }
  }

  TEST(Resampling, ExtrapolatesTheNearestCtVoxelBeyondTheCt)
  {
    const Geometry grid = SmallGrid();
    Image ct(grid);
    for (int k = 0; k < 32; k++)
      for (int j = 0; j < 32; j++)
        for (int i = 0; i < 32; i++)
          ct.At(i, j, k) = static_cast<float>(i);
    RigidTransform shift;
    shift.translation = {{20, 0, 0}};
    const Image resampled = ResampleRigid(ct, grid, shift);
    EXPECT_FLOAT_EQ(resampled.At(5, 3, 3), 15.0f);
    EXPECT_FLOAT_EQ(resampled.At(30, 3, 3), 31.0f);
  }

  TEST(Resampling, CompositeFieldIsRigidAfterDeformable)
  {
    Geometry grid = SmallGrid();
    grid.direction = Rotation({{1, 0, 0}}, 90).matrix;  // axes differ from LPS
    DisplacementField u(grid);
    for (size_t n = 0; n < grid.VoxelCount(); n++)
    {
      u.axis[0][n] = 1.5f;
      u.axis[1][n] = -2.0f;
      u.axis[2][n] = 0.25f * static_cast<float>(n % 7);
    }
    RigidTransform rigid = Rotation({{0, 0, 1}}, 10);
    rigid.translation = {{3, 4, -5}};
    const DisplacementField v = ComposeRigidAfterField(rigid, u);
    for (int k : {0, 13})
      for (int j : {2, 31})
        for (int i : {0, 17})
        {
          const size_t n = grid.Index(i, j, k);
          const Vec3 x = grid.IndexToPoint({{double(i), double(j), double(k)}});
          const Vec3 d = u.LpsAt(n);
          const Vec3 expected = rigid.Apply({{x[0] + d[0], x[1] + d[1], x[2] + d[2]}});
          const Vec3 got = v.LpsAt(n);
          for (int a = 0; a < 3; a++)
          {
            EXPECT_NEAR(x[a] + got[a], expected[a], 1e-4);
          }
        }
  }

  TEST(Resampling, ThroughRigidAndFieldMatchesRigidResampleAndMarksOutside)
  {
    RigidTransform pose = Rotation({{0, 0, 1}}, 5);
    pose.translation = {{4, 2, 30}};
    const Geometry grid = SmallGrid();
    const Image ct = SamplePhantom(grid, {{0, 0, 0}}, RigidTransform());
    const Image viaField = ResampleThroughRigidAndField(ct, pose, DisplacementField(grid), -5000.0f);
    const Image viaRigid = ResampleRigid(ct, grid, pose);
    const Mask coverage = CoverageMask(ct.geometry, grid, pose);
    for (size_t n = 0; n < grid.VoxelCount(); n++)
    {
      if (coverage.voxels[n])
      {
        ASSERT_NEAR(viaField.voxels[n], viaRigid.voxels[n], 0.05) << n;
      }
      else
      {
        ASSERT_EQ(viaField.voxels[n], -5000.0f) << n;
      }
    }
    EXPECT_FLOAT_EQ(viaField.At(16, 16, 31), -5000.0f);  // 30 mm beyond the CT's top
  }

  // The direct form against ITK's resampler through the composite mapping on the same grid,
  // with a field that varies from voxel to voxel and axes that differ from LPS.
  TEST(Resampling, ThroughRigidAndFieldMatchesItkThroughTheComposite)
  {
    Geometry grid = SmallGrid();
    grid.direction = Rotation({{1, 0, 0}}, 90).matrix;
    grid.origin[1] = 31;  // the rotated grid spans -31 .. 31 mm on every axis, the CT only part of it
    const Image ct = SamplePhantom(CubeGrid(44, 1.5, {{-26.25, -36.25, -22.25}}, kIdentity), {{0, 0, 0}},
                                   RigidTransform());
    DisplacementField u(grid);
    for (int k = 0; k < 32; k++)
      for (int j = 0; j < 32; j++)
        for (int i = 0; i < 32; i++)
        {
          const size_t n = grid.Index(i, j, k);
          u.axis[0][n] = static_cast<float>(3 * std::sin(0.2 * j));
          u.axis[1][n] = static_cast<float>(-2 * std::cos(0.3 * k));
          u.axis[2][n] = static_cast<float>(0.1 * i);
        }
    RigidTransform rigid = Rotation({{0, 0.6, 0.8}}, 8);
    rigid.translation = {{6, -4, 10}};
    const Image direct = ResampleThroughRigidAndField(ct, rigid, u, -5000.0f);
    const Image viaItk = ResampleThroughField(ct, ComposeRigidAfterField(rigid, u), grid, -5000.0f);
    size_t inside = 0, edges = 0;  // edges: values between the phantom's flat levels
    for (size_t n = 0; n < grid.VoxelCount(); n++)
    {
      ASSERT_NEAR(direct.voxels[n], viaItk.voxels[n], 0.05) << n;
      inside += direct.voxels[n] != -5000.0f;
      edges += direct.voxels[n] != -5000.0f && direct.voxels[n] != std::round(direct.voxels[n]);
    }
    // Every part of the test is exercised: points beyond the CT, inside it, and interpolated.
    EXPECT_GT(inside, grid.VoxelCount() / 4);
    EXPECT_LT(inside, grid.VoxelCount());
    EXPECT_GT(edges, grid.VoxelCount() / 50);
  }
}
