#include "Exception.h"
#include "Phantom.h"
#include "RegisterCase.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    constexpr float kPadding = -2000;

    // A CBCT of the phantom, padded outside a cylinder of radius 50 mm about the z axis, and a CT
    // of the phantom moved by `pose` that misses the CBCT's lowest 15 mm.
    struct Case
    {
      Image cbct;
      Image ct;
      RigidTransform pose;
    };

    Case MakeCase()
    {
      Case c;
      c.pose = Rotation({{0, 0, 1}}, 3);
      c.pose.translation = {{2, -3, 10}};
      c.cbct = SamplePhantom(CubeGrid(40, 2.5, {{-48.75, -48.75, -48.75}}, kIdentity), {{0, 0, 0}}, RigidTransform());
      const Geometry& g = c.cbct.geometry;
      for (int k = 0; k < 40; k++)
        for (int j = 0; j < 40; j++)
          for (int i = 0; i < 40; i++)
          {
            const Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
            if (p[0] * p[0] + p[1] * p[1] > 50.0 * 50.0)
            {
              c.cbct.At(i, j, k) = kPadding;
            }
          }
      Geometry ctGrid = CubeGrid(56, 2.0, {{-53, -56, -28.75}}, kIdentity);
      ctGrid.size[2] = 48;
      c.ct = SamplePhantom(ctGrid, {{0, 0, 0}}, c.pose);
      return c;
    }

    CaseResult Register(const Case& c, const RegistrationParams& params, const RunContext& context)
    {
      CaseInput input;
      input.ct = &c.ct;
      input.cbct = &c.cbct;
      input.params = params;
      return RegisterCase(input, context);
    }

    RegistrationParams TestParams()
    {
      RegistrationParams params;
      params.device = DeviceChoice::Cpu;
      params.levels = 1;
      params.maxIterationsPerLevel = 20;
      params.cbctPaddingValue = kPadding;
      return params;
    }
  }

  TEST(RegisterCase, RunsAllStagesAndKeepsTheConventions)
  {
    const Case c = MakeCase();
    std::vector<Progress> progress;
    const CaseResult result =
      Register(c, TestParams(), RunContext(nullptr, [&](const Progress& p) { progress.push_back(p); }, nullptr));

    EXPECT_LT(MaxCornerDistance(result.rigid.transform, c.pose, c.cbct.geometry), 1.5);
    ASSERT_FALSE(progress.empty());
    EXPECT_EQ(progress.front().stage, Stage::Rigid);
    EXPECT_EQ(progress.back().stage, Stage::Deformable);
    EXPECT_DOUBLE_EQ(progress.back().fraction, 1.0);
    const ProgressPlan plan({Stage::Rigid, Stage::Resample, Stage::Deformable});
    for (size_t n = 1; n < progress.size(); n++)
    {
      EXPECT_GE(plan.Overall(progress[n]), plan.Overall(progress[n - 1]));
    }
    EXPECT_DOUBLE_EQ(plan.Overall(progress.back()), 1.0);
    EXPECT_GT(result.seconds.Of(Stage::Rigid), 0.0);
    EXPECT_GT(result.seconds.Of(Stage::Deformable), 0.0);
    EXPECT_EQ(result.seconds.Of(Stage::Propagation), 0.0);  // no structures given
    EXPECT_TRUE(result.structures.empty());
    EXPECT_EQ(result.registration.iterationsPerLevel.size(), 1u);
    EXPECT_TRUE(result.registration.field.geometry.SameGridAs(c.cbct.geometry));
    EXPECT_TRUE(result.registration.correctedFixed.geometry.SameGridAs(c.cbct.geometry));
    EXPECT_TRUE(result.deformedCt.geometry.SameGridAs(c.cbct.geometry));

    // Valid: inside the cylinder and where the CT (z from -28.75 - 1 mm) reaches. The composite
    // mapping is R(x + u(x)), and the deformed CT (one interpolation of the original CT through
    // it) agrees with the engine's warp of the rigidly resampled CT.
    const Geometry& g = c.cbct.geometry;
    const DisplacementField composite = result.CompositeField();
    const RigidTransform& rigid = result.rigid.transform;
    double huDifference = 0;
    size_t count = 0;
    for (int k = 0; k < 40; k++)
      for (int j = 0; j < 40; j++)
        for (int i = 0; i < 40; i++)
        {
          const size_t n = g.Index(i, j, k);
          const Vec3 x = g.IndexToPoint({{double(i), double(j), double(k)}});
          const bool inCylinder = x[0] * x[0] + x[1] * x[1] <= 50.0 * 50.0;
          if (!inCylinder || c.pose.Apply(x)[2] < -29.75)
          {
            // No correction where nothing is valid (the outputs cover the whole CBCT grid).
            ASSERT_EQ(result.valid.voxels[n], 0) << i << "," << j << "," << k;
            ASSERT_EQ(result.registration.correctedFixed.voxels[n], c.cbct.voxels[n]);
            ASSERT_EQ(result.registration.a.voxels[n], 1.0f);
            ASSERT_EQ(result.registration.b.voxels[n], 0.0f);
            continue;
          }
          if (!result.valid.voxels[n])
          {
            continue;
          }
          const Vec3 u = result.registration.field.LpsAt(n);
          const Vec3 expected = rigid.Apply({{x[0] + u[0], x[1] + u[1], x[2] + u[2]}});
          const Vec3 v = composite.LpsAt(n);
          for (int a = 0; a < 3; a++)
          {
            ASSERT_NEAR(x[a] + v[a], expected[a], 1e-3);
          }
          huDifference += std::abs(result.deformedCt.voxels[n] - result.registration.deformedMoving.voxels[n]);
          count++;
        }
    ASSERT_GT(count, 20000u);
    EXPECT_LT(huDifference / count, 15.0);
  }

  TEST(RegisterCase, RigidCanBeSkipped)
  {
    const Case c = MakeCase();
    RegistrationParams params = TestParams();
    params.rigid.enabled = false;
    params.maxIterationsPerLevel = 2;
    std::vector<Stage> stages;
    const CaseResult result =
      Register(c, params, RunContext(nullptr, [&](const Progress& p) { stages.push_back(p.stage); }, nullptr));
    EXPECT_EQ(result.rigid.initialization, "disabled");
    EXPECT_EQ(result.rigid.transform.translation, (Vec3{{0, 0, 0}}));
    EXPECT_EQ(std::count(stages.begin(), stages.end(), Stage::Rigid), 0);
  }

  TEST(RegisterCase, CancelStopsTheDeformableStage)
  {
    const Case c = MakeCase();
    RegistrationParams params = TestParams();
    params.rigid.enabled = false;
    std::atomic<bool> cancel{false};
    const RunContext context(
      nullptr,
      [&](const Progress& p) {
        if (p.stage == Stage::Deformable)
        {
          cancel = true;
        }
      },
      &cancel);
    try
    {
      Register(c, params, context);
      FAIL() << "not cancelled";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::Cancelled);
    }
  }

  TEST(RegisterCase, FovMarginKeepsTheForceAndTheCorrectionOffTheBand)
  {
    const Case c = MakeCase();
    RegistrationParams params = TestParams();
    params.rigid.enabled = false;
    params.maxIterationsPerLevel = 2;
    params.fovMarginMm = 10;  // 4 voxels of 2.5 mm
    const CaseResult result = Register(c, params, RunContext());
    const Geometry& g = c.cbct.geometry;
    const int r = 4;
    size_t band = 0, corrected = 0;
    for (int k = 0; k < 40; k++)
      for (int j = 0; j < 40; j++)
        for (int i = 0; i < 40; i++)
        {
          const size_t n = g.Index(i, j, k);
          if (!result.valid.voxels[n])
          {
            continue;
          }
          bool nearEdge = i < r || j < r || k < r || i >= 40 - r || j >= 40 - r || k >= 40 - r;
          for (int dk = -r; dk <= r && !nearEdge; dk++)
            for (int dj = -r; dj <= r && !nearEdge; dj++)
              for (int di = -r; di <= r && !nearEdge; di++)
              {
                nearEdge = !result.valid.voxels[g.Index(i + di, j + dj, k + dk)];
              }
          if (nearEdge)
          {
            band++;
            ASSERT_EQ(result.registration.a.voxels[n], 1.0f) << i << "," << j << "," << k;
            ASSERT_EQ(result.registration.b.voxels[n], 0.0f);
            ASSERT_EQ(result.registration.correctedFixed.voxels[n], c.cbct.voxels[n]);
          }
          else
          {
            corrected += result.registration.a.voxels[n] != 1.0f ? 1 : 0;
          }
        }
    EXPECT_GT(band, 5000u);
    EXPECT_GT(corrected, 1000u);
  }

  TEST(RegisterCase, RefusesImagesThatDoNotOverlap)
  {
    Case c = MakeCase();
    c.ct.geometry.origin[2] += 500;
    RegistrationParams params = TestParams();
    params.rigid.enabled = false;
    try
    {
      Register(c, params, RunContext());
      FAIL() << "accepted";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::BadInput);
      EXPECT_NE(std::string(e.what()).find("do not overlap"), std::string::npos);
    }
  }
}
