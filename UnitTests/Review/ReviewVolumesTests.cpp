// The review volumes recompute what the registration made, from what the REG stores: the CT
// through the rigid transform and through the composite mapping, the field sampled per slice,
// the Jacobian determinant, the structures as masks; and the views drawn from them.
#include "Exception.h"
#include "JacobianDeterminant.h"
#include "RegGrid.h"
#include "Resampling.h"
#include "ReviewViews.h"
#include "ReviewVolumes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace disc
{
  namespace
  {
    Geometry Grid()
    {
      Geometry g;
      g.size = {{24, 20, 10}};
      g.spacing = {{2, 2, 3}};
      g.origin = {{-23, -19, -13.5}};
      return g;
    }

    // A CT whose value is its x coordinate (mm) plus 500 inside a box, a CBCT equal to it.
    Image Ramp(const Geometry& g)
    {
      Image image(g);
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
          {
            const Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
            image.At(i, j, k) = static_cast<float>(p[0] + (std::abs(p[1]) < 8 && std::abs(p[2]) < 6 ? 500 : 0));
          }
      return image;
    }

    Mat4 Identity4()
    {
      Mat4 m{};
      for (int d = 0; d < 4; d++)
      {
        m[d][d] = 1;
      }
      return m;
    }

    // A REG on the image grid with the same displacement `d` (LPS mm) everywhere.
    DeformableRegistrationContents UniformReg(const Geometry& g, const Vec3& d)
    {
      DeformableRegistrationContents reg;
      reg.grid = g;
      reg.preDeformation = Identity4();
      reg.postDeformation = Identity4();
      for (size_t n = 0; n < g.VoxelCount(); n++)
      {
        reg.vectors.insert(reg.vectors.end(), {float(d[0]), float(d[1]), float(d[2])});
      }
      return reg;
    }

    Structure Square(const std::string& name, double z, double half)
    {
      Structure s;
      s.name = name;
      s.color = {{10, 200, 30}};
      s.contours.push_back({{{{-half, -half, z}}, {{half, -half, z}}, {{half, half, z}}, {{-half, half, z}}}});
      return s;
    }
  }

  TEST(JacobianDeterminantMap, IsOnePlusTheStretch)
  {
    Geometry g = Grid();
    DisplacementField field(g);
    for (int k = 0; k < g.size[2]; k++)
      for (int j = 0; j < g.size[1]; j++)
        for (int i = 0; i < g.size[0]; i++)
          field.axis[0][g.Index(i, j, k)] = static_cast<float>(0.25 * i * g.spacing[0]);  // du0/dx0 = 0.25
    const Image det = JacobianDeterminantMap(field);
    EXPECT_NEAR(det.At(5, 5, 5), 1.25, 1e-5);
    EXPECT_NEAR(det.At(0, 0, 0), 1.25, 1e-5);  // one-sided at the border
    for (float& u : field.axis[0])
    {
      u *= -8;  // du0/dx0 = -2: the mapping folds
    }
    EXPECT_NEAR(JacobianDeterminantMap(field).At(3, 4, 5), -1, 1e-5);
  }

  TEST(BuildReviewVolumes, RecomputesTheDeformedCtThroughTheStoredField)
  {
    const Geometry g = Grid();
    const Image ct = Ramp(g), cbct = Ramp(g);
    const DeformableRegistrationContents reg = UniformReg(g, {{4, 0, 0}});
    const std::vector<Structure> ctStructures{Square("Box", 1.5, 6)};
    ReviewInputs in;
    in.ct = &ct;
    in.cbct = &cbct;
    in.correctedCbct = &cbct;
    in.registration = &reg;
    in.ctStructures = &ctStructures;
    const ReviewVolumes v = BuildReviewVolumes(in);
    // Pull convention: the deformed CT at x is the CT at x + 4 mm (inside the CT).
    EXPECT_EQ(v.deformedCt.At(5, 10, 5), static_cast<int16_t>(std::lround(ct.At(7, 10, 5))));
    EXPECT_EQ(v.rigidCt.At(5, 10, 5), static_cast<int16_t>(std::lround(ct.At(5, 10, 5))));
    EXPECT_NEAR(v.maxDisplacementMm, 4, 1e-4);
    EXPECT_NEAR(v.minJacobian, 1, 1e-5);
    EXPECT_EQ(v.shareFolded, 0);

    const FieldSlice f = SampleFieldSlice(v, Plane::Axial, 5);
    EXPECT_NEAR(f.magnitude.At(3, 3), 4, 1e-4);
    EXPECT_NEAR(f.dx.At(3, 3), 2, 1e-4);  // 4 mm on 2 mm pixels
    EXPECT_NEAR(f.dy.At(3, 3), 0, 1e-4);
    const FieldSlice c = SampleFieldSlice(v, Plane::Sagittal, 5);
    EXPECT_NEAR(c.dx.At(3, 3), 0, 1e-4);  // x is the CBCT's j there
    EXPECT_THROW(SampleFieldSlice(v, Plane::Axial, 10), Exception);

    // The 12 mm square at z = 1.5 (slice 5): 6 x 6 voxels of 2 x 2 x 3 mm.
    ASSERT_EQ(v.ctStructures.size(), 1u);
    EXPECT_NEAR(v.ctStructures[0].volumeCc, 36 * 12 / 1000.0, 1e-9);
    const Slice<uint8_t> on = v.ctStructures[0].SliceOf(g, Plane::Axial, 5);
    EXPECT_EQ(on.At(12, 10), 1);
    EXPECT_EQ(on.At(2, 2), 0);
    const Slice<uint8_t> off = v.ctStructures[0].SliceOf(g, Plane::Axial, 2);
    EXPECT_EQ(std::count(off.values.begin(), off.values.end(), 1), 0);
  }

  // The deformed CT is resampled through the composite mapping interpolated from the REG's grid:
  // the same image as the REG's field first brought onto the CBCT grid, then composed with R.
  TEST(BuildReviewVolumes, TheDeformedCtFromTheRegGridIsTheOneFromTheFieldOnTheCbctGrid)
  {
    const Geometry g = Grid();
    const Image ct = Ramp(g);
    DeformableRegistrationContents reg = UniformReg(CoarseVectorGrid(g, 5.0), {{0, 0, 0}});
    reg.preDeformation[0][3] = 1.5;  // with a rigid part
    reg.preDeformation[2][3] = -2;
    for (size_t n = 0; n < reg.grid.VoxelCount(); n++)
    {
      const double x = static_cast<double>(n % reg.grid.size[0]) / reg.grid.size[0];
      const double y = static_cast<double>(n / reg.grid.size[0] % reg.grid.size[1]) / reg.grid.size[1];
      reg.vectors[3 * n] = static_cast<float>(3 * std::sin(5 * x));
      reg.vectors[3 * n + 1] = static_cast<float>(2 * std::cos(3 * y));
      reg.vectors[3 * n + 2] = static_cast<float>(x - y);
    }
    ReviewInputs in;
    in.ct = &ct;
    in.cbct = &ct;
    in.correctedCbct = &ct;
    in.registration = &reg;
    const ReviewVolumes v = BuildReviewVolumes(in);
    const float outside = *std::min_element(ct.voxels.begin(), ct.voxels.end());
    const Image expected =
      ResampleThroughRigidAndField(ct, reg.RegisteredToSource(), ResampleField(reg.EngineField(), g), outside);
    size_t moved = 0;
    for (size_t n = 0; n < expected.voxels.size(); n++)
    {
      EXPECT_NEAR(v.deformedCt.voxels[n], expected.voxels[n], 0.51) << n;  // int16 rounding
      moved += std::abs(expected.voxels[n] - ct.voxels[n]) > 1;
    }
    EXPECT_GT(moved, expected.voxels.size() / 2);
  }

  TEST(BuildReviewVolumes, RefusesACorrectedCbctOnAnotherGrid)
  {
    const Geometry g = Grid();
    Geometry other = g;
    other.size[2] = 9;
    const Image ct = Ramp(g), corrected = Ramp(other);
    const DeformableRegistrationContents reg = UniformReg(g, {{0, 0, 0}});
    ReviewInputs in;
    in.ct = &ct;
    in.cbct = &ct;
    in.correctedCbct = &corrected;
    in.registration = &reg;
    EXPECT_THROW(BuildReviewVolumes(in), Exception);
  }

  TEST(RenderView, DrawsEveryViewAndTheCheckerboardAlternatesItsSources)
  {
    const Geometry g = Grid();
    const Image ct = Ramp(g), cbct = Ramp(g);
    const DeformableRegistrationContents reg = UniformReg(g, {{4, 0, 0}});
    const std::vector<Structure> structures{Square("Box", 1.5, 6)};
    ReviewInputs in;
    in.ct = &ct;
    in.cbct = &cbct;
    in.correctedCbct = &cbct;
    in.registration = &reg;
    in.ctStructures = &structures;
    in.cbctStructures = &structures;
    const ReviewVolumes v = BuildReviewVolumes(in);
    ViewRequest r;
    r.index = 5;
    r.window = {0, 100};
    for (const std::string& view : ViewNames())
    {
      r.view = view;
      const RgbPicture p = RenderView(v, r);
      EXPECT_EQ(p.width, 24) << view;
      EXPECT_EQ(p.height, 20) << view;
    }
    r.view = "checker-deformed";
    r.tile = 4;
    const RgbPicture checker = RenderView(v, r);
    r.view = "cbct";
    const RgbPicture a = RenderView(v, r);
    r.view = "deformed";
    const RgbPicture b = RenderView(v, r);
    EXPECT_EQ(checker.Get(1, 1), a.Get(1, 1));
    EXPECT_EQ(checker.Get(5, 1), b.Get(5, 1));
    EXPECT_NE(a.Get(5, 1), b.Get(5, 1));  // the sources differ there (the CT moved by 4 mm)

    r.view = "cbct-structures";
    const RgbPicture outlined = RenderView(v, r);
    EXPECT_EQ(outlined.Get(9, 7), structures[0].color);  // the square's corner voxel
    r.view = "nothing";
    EXPECT_THROW(RenderView(v, r), Exception);
  }
}
