#include "Exception.h"
#include "Geometry.h"
#include "Params.h"
#include "Pyramid.h"
#include "backends/cpu/CpuBackend.h"
#include "backends/cpu/CpuSteps.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace disc;

namespace
{
  Geometry Oblique()
  {
    Geometry g;
    g.size = {{9, 8, 5}};
    g.spacing = {{0.9, 1.1, 2.5}};
    g.origin = {{-120, 33, 450}};
    const double c = std::cos(0.3), s = std::sin(0.3);
    g.direction = {{{{c, -s, 0}}, {{s, c, 0}}, {{0, 0, 1}}}};
    return g;
  }
}

TEST(Geometry, IndexPointRoundTripWithObliqueDirection)
{
  const Geometry g = Oblique();
  const Vec3 p = g.IndexToPoint({{2.5, -1, 3}});
  const Vec3 back = g.PointToIndex(p);
  EXPECT_NEAR(back[0], 2.5, 1e-9);
  EXPECT_NEAR(back[1], -1, 1e-9);
  EXPECT_NEAR(back[2], 3, 1e-9);
  const Vec3 v = g.AxesToLps({{1, 2, 3}});
  const Vec3 w = g.LpsToAxes(v);
  EXPECT_NEAR(w[1], 2, 1e-12);
  EXPECT_NEAR(v[0], std::cos(0.3) - 2 * std::sin(0.3), 1e-12);
}

TEST(Geometry, ContainsTheOuterBoundaryOfItsVoxels)
{
  const Geometry g = Oblique();  // 9 x 8 x 5
  EXPECT_TRUE(g.ContainsIndex({{-0.5, -0.5, -0.5}}));
  EXPECT_TRUE(g.ContainsIndex({{8.5, 7.5, 4.5}}));
  EXPECT_FALSE(g.ContainsIndex({{8.51, 3, 2}}));
  EXPECT_FALSE(g.ContainsIndex({{4, -0.51, 2}}));
  EXPECT_FALSE(g.ContainsIndex({{4, 3, 4.51}}));
  EXPECT_FALSE(g.ContainsIndex({{4, 3, NAN}}));
}

TEST(Geometry, ValidateRejectsBadGrids)
{
  Geometry g = Oblique();
  EXPECT_NO_THROW(g.Validate("CT"));
  g.spacing[1] = 0;
  EXPECT_THROW(g.Validate("CT"), Exception);
  g = Oblique();
  g.direction[0][0] = 2;
  EXPECT_THROW(g.Validate("CT"), Exception);
}

TEST(Pyramid, LevelGridsCoverTheFullGridWithCentredVoxels)
{
  const Geometry full = Oblique();
  const Geometry level = LevelGeometry(full, 2);
  EXPECT_EQ(level.size[0], 5);
  EXPECT_EQ(level.size[1], 4);
  EXPECT_EQ(level.size[2], 3);
  EXPECT_DOUBLE_EQ(level.spacing[2], 5.0);
  // Coarse voxel 0 is centred between full voxels 0 and 1.
  const Vec3 expected = full.IndexToPoint({{0.5, 0.5, 0.5}});
  for (int a = 0; a < 3; a++)
  {
    EXPECT_NEAR(level.origin[a], expected[a], 1e-9);
  }
  EXPECT_TRUE(LevelGeometry(full, 1).SameGridAs(full));
}

TEST(Pyramid, DownsamplingAveragesEachBlock)
{
  Geometry full;
  full.size = {{8, 8, 4}};
  Image fixed(full), moving(full);
  Mask valid(full, 1);
  for (int k = 0; k < 4; k++)
    for (int j = 0; j < 8; j++)
      for (int i = 0; i < 8; i++)
      {
        fixed.At(i, j, k) = static_cast<float>(i + 2 * j + 3 * k);
        moving.At(i, j, k) = fixed.At(i, j, k);
      }
  CpuBackend backend(2);
  backend.SetInputs(fixed, moving, valid);
  backend.BeginLevel(LevelGeometry(full, 2), 2);
  const Image coarse = backend.DownloadCorrected();
  // The block mean of a linear function is its value at the block centre.
  EXPECT_FLOAT_EQ(coarse.At(1, 2, 1), 2.5f + 2 * 4.5f + 3 * 2.5f);
}

TEST(Pyramid, UpsamplingReproducesALinearFieldInside)
{
  Geometry full;
  full.size = {{8, 6, 4}};
  CpuLevel coarse, fine;
  coarse.grid = LevelGeometry(full, 2);
  coarse.shrink = 2;
  fine.grid = full;
  fine.shrink = 1;
  for (int c = 0; c < 3; c++)
  {
    coarse.field[c].assign(coarse.grid.VoxelCount(), 0);
    fine.field[c].assign(full.VoxelCount(), 0);
  }
  // u_x = 0.1 x + 0.2 y - 0.3 z in full-resolution index units, sampled at coarse centres.
  for (int k = 0; k < coarse.grid.size[2]; k++)
    for (int j = 0; j < coarse.grid.size[1]; j++)
      for (int i = 0; i < coarse.grid.size[0]; i++)
        coarse.field[0][coarse.grid.Index(i, j, k)] =
          static_cast<float>(0.1 * (2 * i + 0.5) + 0.2 * (2 * j + 0.5) - 0.3 * (2 * k + 0.5));
  UpsampleField(coarse, fine, 2);
  for (int k = 1; k <= 2; k++)
    for (int j = 1; j <= 4; j++)
      for (int i = 1; i <= 6; i++)
        EXPECT_NEAR(fine.field[0][full.Index(i, j, k)], 0.1 * i + 0.2 * j - 0.3 * k, 1e-5);
}

TEST(Params, DefaultsAreValidAndBadValuesNameTheParameter)
{
  RegistrationParams p;
  EXPECT_NO_THROW(p.Validate());
  p.levels = 0;
  try
  {
    p.Validate();
    FAIL();
  }
  catch (const Exception& e)
  {
    EXPECT_EQ(e.GetKind(), ErrorKind::BadParameter);
    EXPECT_NE(std::string(e.what()).find("Levels"), std::string::npos);
  }
  p = RegistrationParams();
  p.rigid.samplesPerLevel = 10;
  EXPECT_THROW(p.Validate(), Exception);
  p = RegistrationParams();
  p.rigid.finestSpacingMm = 0;
  EXPECT_THROW(p.Validate(), Exception);
  p = RegistrationParams();
  p.aMin = 2;
  p.aMax = 1;
  EXPECT_THROW(p.Validate(), Exception);
  EXPECT_EQ(ParseMode("demons"), Mode::Demons);
  EXPECT_EQ(ParseForceType(ToString(ForceType::Active)), ForceType::Active);
  EXPECT_THROW(ParseDeviceChoice("gpu"), Exception);
}
