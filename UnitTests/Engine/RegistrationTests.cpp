// The whole driver on the CPU back end: recovery of a known deformation, with and without an
// intensity bias, and the driver's contract (errors, progress, cancellation, stopping).
#include "Exception.h"
#include "Registration.h"
#include "SyntheticPair.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace disc;
using namespace disc::test;

namespace
{
  RegistrationResult Register(const SyntheticPair& pair, Mode mode,
                              RegistrationParams params = RegistrationParams())
  {
    params.mode = mode;
    auto backend = CreateCpuBackend(2);
    DeformableRegistration registration(params, *backend);
    return registration.Run({&pair.cbct, &pair.ct, &pair.valid}, RunContext());
  }

  double VoxelMm(const SyntheticPair& pair)
  {
    const auto& s = pair.ct.geometry.spacing;
    return std::min(s[0], std::min(s[1], s[2]));
  }

  const SyntheticPair& IdenticalIntensities()
  {
    static const SyntheticPair pair = MakeSyntheticPair(PairOptions());
    return pair;
  }

  const SyntheticPair& Biased()
  {
    static const SyntheticPair pair = [] {
      PairOptions o;
      o.gainAmplitude = 0.1;      // up to 10% shading of the attenuation (~100 HU in tissue)
      o.biasAmplitudeHU = -80;    // cupping-like additive bias towards the edge
      o.offsetHU = 90;            // global HU shift
      o.noiseHU = 15;
      return MakeSyntheticPair(o);
    }();
    return pair;
  }
}

TEST(Registration, RecoversAKnownDeformationWithIdenticalIntensities)
{
  const SyntheticPair& pair = IdenticalIntensities();
  const double before = MeanFieldError(DisplacementField(pair.ct.geometry), pair.truth, pair.body);
  // The truth varies over half the 48-voxel grid: lighter smoothing than the default. Without
  // noise, the default a_min (0.1 x median(a)) lets the correction take up part of the last
  // misalignment (0.72 mm against 0.55 mm with the published range, measured): the published
  // range here, the defaults on the noisy pairs below.
  RegistrationParams params;
  params.smoothingSigma = 1.5;
  params.aMinFactor = 0.5;
  params.aMaxFactor = 1.5;
  for (Mode mode : {Mode::Demons, Mode::Disc})
  {
    const RegistrationResult r = Register(pair, mode, params);
    const double error = MeanFieldError(r.field, pair.truth, pair.body);
    EXPECT_LT(error, 0.5 * VoxelMm(pair)) << ToString(mode) << ": error " << error
                                          << " mm, before " << before << " mm";
    EXPECT_LT(error, 0.3 * before);
    EXPECT_EQ(r.backend, "cpu");
  }
}

TEST(Registration, DiscRecoversTheDeformationUnderBiasAndCorrectsTheCbct)
{
  const SyntheticPair& pair = Biased();
  const RegistrationResult disc = Register(pair, Mode::Disc);
  const RegistrationResult demons = Register(pair, Mode::Demons);
  const double discError = MeanFieldError(disc.field, pair.truth, pair.body);
  const double demonsError = MeanFieldError(demons.field, pair.truth, pair.body);
  EXPECT_LT(discError, VoxelMm(pair)) << "DISC " << discError << " mm";
  EXPECT_GT(demonsError, 1.2 * discError) << "demons " << demonsError << " mm vs DISC "
                                          << discError << " mm";
  // The corrected CBCT approaches the unbiased anatomy (in CT HU).
  const double before = MeanAbsoluteDifference(pair.cbct, pair.cbctUnbiased, pair.body);
  const double after = MeanAbsoluteDifference(disc.correctedFixed, pair.cbctUnbiased, pair.body);
  EXPECT_LT(after, 0.5 * before) << "HU MAE " << before << " -> " << after;
  EXPECT_LT(disc.deltaHU, 0);  // the mean shift undoes part of the offset
  EXPECT_GT(disc.medianA, 0.6);
  EXPECT_LT(disc.medianA, 1.4);
  const RegistrationParams defaults;
  EXPECT_DOUBLE_EQ(disc.aMin, defaults.aMinFactor * disc.medianA);
  EXPECT_DOUBLE_EQ(disc.aMax, defaults.aMaxFactor * disc.medianA);
  EXPECT_DOUBLE_EQ(disc.hu0, std::max(2 * std::abs(disc.deltaHU), 50.0));
}

TEST(Registration, ConvergesBeforeTheIterationCapAndLogsEveryIteration)
{
  const SyntheticPair& pair = IdenticalIntensities();
  RegistrationParams params;
  params.maxIterationsPerLevel = 1000;
  const RegistrationResult r = Register(pair, Mode::Disc, params);
  ASSERT_EQ(r.iterationsPerLevel.size(), 2u);
  size_t total = 0;
  for (int level = 0; level < 2; level++)
  {
    EXPECT_GT(r.iterationsPerLevel[level], params.stopWindow);
    EXPECT_LT(r.iterationsPerLevel[level], 1000);
    total += r.iterationsPerLevel[level];
  }
  ASSERT_EQ(r.log.size(), total);
  EXPECT_EQ(r.log.front().level, 1);  // coarse first
  EXPECT_TRUE(std::isnan(r.log.front().l));  // the field starts at zero
  EXPECT_TRUE(std::isfinite(r.log.back().l));
  EXPECT_TRUE(std::isfinite(r.log.back().meanA));
  EXPECT_EQ(r.log.back().level, 0);
  // The timings partition the run: preparation, each level, then the downloads.
  EXPECT_GT(r.secondsBeforeLevels, 0.0);
  EXPECT_LE(r.secondsBeforeLevels + r.secondsPerLevel[0] + r.secondsPerLevel[1], r.seconds);
  EXPECT_LE(r.secondsBeforeLevels, r.log.front().seconds);
}

// The full-resolution level keeps its own, longer window; the coarse level runs as before, and a
// StopWindow longer than it wins (the integration checks' endless jobs rely on that).
TEST(Registration, TheFullLevelRunsAtLeastItsOwnWindow)
{
  const SyntheticPair& pair = IdenticalIntensities();
  RegistrationParams same;
  same.fullLevelStopWindow = 0;
  RegistrationParams longer;
  longer.fullLevelStopWindow = 25;
  const RegistrationResult a = Register(pair, Mode::Disc, same), b = Register(pair, Mode::Disc, longer);
  ASSERT_EQ(a.iterationsPerLevel.size(), 2u);
  ASSERT_EQ(b.iterationsPerLevel.size(), 2u);
  EXPECT_EQ(a.iterationsPerLevel[1], b.iterationsPerLevel[1]);
  EXPECT_GT(a.iterationsPerLevel[0], same.stopWindow);
  EXPECT_LE(a.iterationsPerLevel[0], 25);  // this pair's full level stops well before 26 with window 10
  EXPECT_GT(b.iterationsPerLevel[0], 25);
  EXPECT_EQ(longer.StopWindowOfLevel(1), longer.stopWindow);
  RegistrationParams endless = longer;
  endless.stopWindow = 1000;
  EXPECT_EQ(endless.StopWindowOfLevel(0), 1000);
}

TEST(Registration, ReportsProgressAndStopsWhenCancelled)
{
  const SyntheticPair& pair = IdenticalIntensities();
  auto backend = CreateCpuBackend(2);
  DeformableRegistration registration(RegistrationParams(), *backend);
  std::atomic<bool> cancel(false);
  double last = -1;
  bool monotonic = true;
  const RunContext context(
    nullptr,
    [&](const Progress& p) {
      monotonic = monotonic && p.stage == Stage::Deformable && p.fraction >= last && p.fraction <= 1;
      last = p.fraction;
      if (p.iteration == 5)
      {
        cancel = true;
      }
    },
    &cancel);
  try
  {
    registration.Run({&pair.cbct, &pair.ct, &pair.valid}, context);
    FAIL() << "not cancelled";
  }
  catch (const Exception& e)
  {
    EXPECT_EQ(e.GetKind(), ErrorKind::Cancelled);
  }
  EXPECT_TRUE(monotonic);
  EXPECT_GT(last, 0);
}

TEST(Registration, RejectsInputsThatCannotBeRegistered)
{
  const SyntheticPair& pair = IdenticalIntensities();
  auto backend = CreateCpuBackend(2);
  DeformableRegistration registration(RegistrationParams(), *backend);

  Image otherGrid = pair.ct;
  otherGrid.geometry.spacing[0] *= 2;
  EXPECT_THROW(registration.Run({&pair.cbct, &otherGrid, &pair.valid}, RunContext()), Exception);

  const Mask nothing(pair.ct.geometry, 0);
  try
  {
    registration.Run({&pair.cbct, &pair.ct, &nothing}, RunContext());
    FAIL();
  }
  catch (const Exception& e)
  {
    EXPECT_EQ(e.GetKind(), ErrorKind::BadInput);
  }

  RegistrationParams bad;
  bad.smoothingSigma = -1;
  EXPECT_THROW(DeformableRegistration(bad, *backend), Exception);
}

TEST(Registration, InvalidVoxelsGetNoForceAndKeepTheirCbctValues)
{
  const SyntheticPair& pair = IdenticalIntensities();
  Mask valid = pair.valid;
  const Geometry& g = valid.geometry;
  for (int k = 0; k < g.size[2]; k++)
    for (int j = 0; j < g.size[1]; j++)
      for (int i = 0; i < g.size[0] / 3; i++)
        valid.At(i, j, k) = 0;
  RegistrationParams params;
  auto backend = CreateCpuBackend(2);
  DeformableRegistration registration(params, *backend);
  const RegistrationResult r = registration.Run({&pair.cbct, &pair.ct, &valid}, RunContext());
  for (size_t v = 0; v < valid.voxels.size(); v++)
  {
    if (!valid.voxels[v])
    {
      ASSERT_EQ(r.correctedFixed.voxels[v], pair.cbct.voxels[v]);
    }
  }
  // Invalid voxels are left to the smoothing alone: the field is small far inside them.
  const size_t far = g.Index(0, g.size[1] / 2, g.size[2] / 2);
  EXPECT_LT(std::abs(r.field.axis[0][far]) + std::abs(r.field.axis[1][far]), 2.0);
}

TEST(Registration, NoiseBelowTheDifferenceThresholdDoesNotMoveTheField)
{
  // The same anatomy (CT quantised to whole HU, with flat air and tissue), the CBCT with
  // +-0.5 HU of noise: the truth is zero and the field must stay there.
  PairOptions o;
  o.deformationMm = 0;
  SyntheticPair pair = MakeSyntheticPair(o);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(-0.5f, 0.5f);
  for (size_t v = 0; v < pair.ct.voxels.size(); v++)
  {
    pair.ct.voxels[v] = std::round(pair.ct.voxels[v]);
    pair.cbct.voxels[v] = pair.ct.voxels[v] + noise(rng);
  }
  for (Mode mode : {Mode::Demons, Mode::Disc})
  {
    const RegistrationResult r = Register(pair, mode);
    EXPECT_LT(MeanFieldError(r.field, pair.truth, pair.valid), 0.01) << ToString(mode);
    EXPECT_LT(r.iterationsPerLevel[0], 30) << ToString(mode);  // nothing to do: it stops
  }
  // Without the threshold, eq. 1 turns the noise into steps and the field drifts.
  RegistrationParams raw;
  raw.intensityDifferenceThreshold = 0;
  const RegistrationResult drifted = Register(pair, Mode::Disc, raw);
  EXPECT_GT(MeanFieldError(drifted.field, pair.truth, pair.valid), 0.3);
}

TEST(Registration, DownloadsOnlyTheResultsAskedFor)
{
  const SyntheticPair& pair = IdenticalIntensities();
  RegistrationParams params;
  params.maxIterationsPerLevel = 5;
  auto backend = CreateCpuBackend(2);
  const RegistrationResult all =
    DeformableRegistration(params, *backend).Run({&pair.cbct, &pair.ct, &pair.valid}, RunContext());
  RegistrationInputs fieldOnly{&pair.cbct, &pair.ct, &pair.valid};
  fieldOnly.outputs.warped = false;
  fieldOnly.outputs.corrected = false;
  fieldOnly.outputs.maps = false;
  const RegistrationResult some = DeformableRegistration(params, *backend).Run(fieldOnly, RunContext());
  EXPECT_TRUE(some.deformedMoving.voxels.empty());
  EXPECT_TRUE(some.correctedFixed.voxels.empty());
  EXPECT_TRUE(some.a.voxels.empty());
  EXPECT_TRUE(some.b.voxels.empty());
  ASSERT_FALSE(all.deformedMoving.voxels.empty());
  for (int a = 0; a < 3; a++)
  {
    EXPECT_EQ(all.field.axis[a], some.field.axis[a]);  // what is downloaded does not change the run
  }
}
