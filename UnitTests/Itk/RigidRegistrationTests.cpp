#include "Exception.h"
#include "Phantom.h"
#include "RigidRegistration.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};

    // The CT is the phantom moved by `pose`, so the CBCT -> CT mapping to recover is `pose`.
    struct Pair
    {
      Image cbct;
      Image ct;
    };

    Pair MakePair(const RigidTransform& pose)
    {
      const Geometry cbctGrid = CubeGrid(64, 2.0, {{-63, -63, -63}}, kIdentity);
      const Vec3 ctCentre = pose.Apply({{0, 0, 0}});
      const Geometry ctGrid =
        CubeGrid(72, 1.9, {{ctCentre[0] - 67.45, ctCentre[1] - 67.45, ctCentre[2] - 67.45}}, kIdentity);
      return {SamplePhantom(cbctGrid, {{0, 0, 0}}, RigidTransform()),
              SamplePhantom(ctGrid, {{0, 0, 0}}, pose)};
    }

    RigidTransform Pose(const Vec3& translation, const Vec3& axis, double degrees)
    {
      RigidTransform pose = Rotation(axis, degrees);
      pose.translation = translation;
      return pose;
    }

    RigidParams TestParams()
    {
      RigidParams params;
      params.iterationsPerLevel = 100;
      return params;
    }
  }

  // Tolerance: 1 mm (half a CBCT voxel) at the corners of the CBCT grid, 109 mm from its centre.
  TEST(RigidRegistration, RecoversShiftAndRotationInSharedFrame)
  {
    const RigidTransform pose = Pose({{4, -9, 15}}, {{0.3, 0.2, 0.932738}}, 6);
    const Pair pair = MakePair(pose);
    std::vector<double> fractions;
    const RunContext context(nullptr, [&](const Progress& p) { fractions.push_back(p.fraction); }, nullptr);
    const RigidResult result = RegisterRigid(pair.cbct, nullptr, pair.ct, TestParams(), context);

    EXPECT_LT(MaxCornerDistance(result.transform, pose, pair.cbct.geometry), 1.0);
    EXPECT_EQ(result.iterationsPerLevel.size(), 3u);
    ASSERT_FALSE(fractions.empty());
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
    EXPECT_LE(fractions.back(), 1.0);
  }

  TEST(RigidRegistration, RecoversPoseBetweenFramesFarApart)
  {
    const RigidTransform pose = Pose({{260, -140, 415}}, {{0.8, 0.0, 0.6}}, -5);
    const Pair pair = MakePair(pose);
    const RigidResult result = RegisterRigid(pair.cbct, nullptr, pair.ct, TestParams(), {});

    EXPECT_NE(result.initialization, "identity");
    EXPECT_LT(MaxCornerDistance(result.transform, pose, pair.cbct.geometry), 1.0);
  }

  TEST(RigidRegistration, FixedMaskLimitsTheMetric)
  {
    // Half of the CBCT is replaced by a constant; masked out, it must not disturb the result.
    const RigidTransform pose = Pose({{-7, 5, 12}}, {{0, 0, 1}}, 4);
    Pair pair = MakePair(pose);
    Mask mask(pair.cbct.geometry, 1);
    for (int k = 0; k < 64; k++)
    {
      for (int j = 0; j < 64; j++)
      {
        for (int i = 0; i < 20; i++)
        {
          pair.cbct.At(i, j, k) = -1000;
          mask.At(i, j, k) = 0;
        }
      }
    }
    const RigidResult result = RegisterRigid(pair.cbct, &mask, pair.ct, TestParams(), {});
    EXPECT_LT(MaxCornerDistance(result.transform, pose, pair.cbct.geometry), 1.0);
  }

  TEST(RigidRegistration, CancelFlagStopsIt)
  {
    const Pair pair = MakePair(Pose({{3, 0, 0}}, {{0, 0, 1}}, 0));
    std::atomic<bool> cancel{false};
    const RunContext context(nullptr, [&](const Progress&) { cancel = true; }, &cancel);
    try
    {
      RegisterRigid(pair.cbct, nullptr, pair.ct, TestParams(), context);
      FAIL() << "not cancelled";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(e.GetKind(), ErrorKind::Cancelled);
    }
  }
}
