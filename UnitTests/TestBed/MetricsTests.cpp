#include "FieldMetrics.h"
#include "Fft.h"
#include "Fsim.h"
#include "ImageMetrics.h"
#include "OverlapMetrics.h"
#include "Random.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace disc;

namespace
{
  Geometry Grid(int nx, int ny, int nz, Vec3 spacing = {{1, 1, 1}})
  {
    Geometry g;
    g.size = {{nx, ny, nz}};
    g.spacing = spacing;
    return g;
  }

  Mask Box(const Geometry& g, std::array<int, 3> lo, std::array<int, 3> hi)
  {
    Mask m(g, 0);
    for (int k = lo[2]; k < hi[2]; k++)
      for (int j = lo[1]; j < hi[1]; j++)
        for (int i = lo[0]; i < hi[0]; i++)
          m.At(i, j, k) = 1;
    return m;
  }

  // A textured test image: blobs and ramps in 0..255.
  std::vector<double> Pattern(int w, int h, double shift)
  {
    std::vector<double> image(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; y++)
      for (int x = 0; x < w; x++)
      {
        double xs = x - shift;
        double v = 128 + 60 * std::sin(xs / 5.0) * std::cos(y / 7.0) + (std::hypot(xs - 30, y - 30) < 12 ? 50 : 0);
        image[static_cast<size_t>(y) * w + x] = v;
      }
    return image;
  }
}

TEST(FieldMetrics, ErrorOfAConstantOffsetIsThatOffset)
{
  Geometry g = Grid(6, 5, 4);
  DisplacementField truth(g), estimate(g);
  for (size_t v = 0; v < g.VoxelCount(); v++)
  {
    truth.axis[0][v] = 1.0f;
    estimate.axis[0][v] = 1.0f;
    estimate.axis[1][v] = 2.0f;
  }
  Mask all(g, 1);
  ErrorStats same = FieldError(truth, truth, all);
  EXPECT_EQ(same.mean, 0);
  EXPECT_EQ(same.max, 0);
  ErrorStats off = FieldError(estimate, truth, all);
  EXPECT_NEAR(off.mean, 2, 1e-6);
  EXPECT_NEAR(off.p95, 2, 1e-6);
  EXPECT_NEAR(off.max, 2, 1e-6);
  EXPECT_EQ(off.count, g.VoxelCount());
  EXPECT_EQ(FieldError(estimate, truth, Mask(g, 0)).count, 0u);
}

TEST(FieldMetrics, JacobianOfScalingAndFolding)
{
  Geometry g = Grid(8, 8, 8, {{1, 2, 3}});
  DisplacementField scaling(g), folding(g);
  for (int k = 0; k < 8; k++)
    for (int j = 0; j < 8; j++)
      for (int i = 0; i < 8; i++)
      {
        size_t v = g.Index(i, j, k);
        Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
        for (int a = 0; a < 3; a++)
        {
          scaling.axis[a][v] = static_cast<float>(0.1 * p[a]);
        }
        folding.axis[0][v] = static_cast<float>(-2 * p[0]);
      }
  Mask all(g, 1);
  JacobianStats s = JacobianDeterminant(scaling, all);
  EXPECT_NEAR(s.min, 1.331, 1e-4);
  EXPECT_NEAR(s.max, 1.331, 1e-4);
  EXPECT_EQ(s.shareNonPositive, 0);
  JacobianStats f = JacobianDeterminant(folding, all);
  EXPECT_NEAR(f.max, -1, 1e-4);
  EXPECT_EQ(f.shareNonPositive, 1);
  EXPECT_NEAR(JacobianDeterminant(DisplacementField(g), all).min, 1, 1e-12);
}

TEST(OverlapMetrics, DiceOfIdenticalDisjointAndHalfOverlapping)
{
  Geometry g = Grid(20, 10, 10);
  Mask a = Box(g, {{0, 0, 0}}, {{10, 10, 10}});
  EXPECT_EQ(Dice(a, a), 1);
  EXPECT_EQ(Dice(a, Box(g, {{10, 0, 0}}, {{20, 10, 10}})), 0);
  EXPECT_NEAR(Dice(a, Box(g, {{5, 0, 0}}, {{15, 10, 10}})), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(Dice(Mask(g, 0), Mask(g, 0))));
}

TEST(OverlapMetrics, HausdorffOfKnownShapes)
{
  Geometry g = Grid(12, 12, 12, {{1, 2, 3}});
  Mask a = Box(g, {{2, 2, 2}}, {{8, 8, 8}});
  EXPECT_EQ(Hausdorff95(a, a), 0);
  Mask p(g, 0), q(g, 0);
  p.At(5, 5, 5) = 1;
  q.At(5, 8, 5) = 1;  // 3 voxels of 2 mm apart
  EXPECT_NEAR(Hausdorff95(p, q), 6.0, 1e-6);
  q.At(5, 8, 5) = 0;
  q.At(9, 5, 7) = 1;  // 4 mm along x, 6 mm along z
  EXPECT_NEAR(Hausdorff95(p, q), std::sqrt(16.0 + 36.0), 1e-5);
  EXPECT_TRUE(std::isnan(Hausdorff95(a, Mask(g, 0))));
}

TEST(OverlapMetrics, DistanceTransformMatchesBruteForce)
{
  Geometry g = Grid(9, 7, 5, {{0.8, 1.3, 2.5}});
  Mask m(g, 0);
  Random random(5);
  for (auto& v : m.voxels)
  {
    v = random.Uniform() < 0.05 ? 1 : 0;
  }
  m.At(0, 0, 0) = 1;
  Image d = SquaredDistanceTo(m);
  for (int k = 0; k < 5; k++)
    for (int j = 0; j < 7; j++)
      for (int i = 0; i < 9; i++)
      {
        double best = 1e30;
        for (int kk = 0; kk < 5; kk++)
          for (int jj = 0; jj < 7; jj++)
            for (int ii = 0; ii < 9; ii++)
              if (m.At(ii, jj, kk))
              {
                double dx = (i - ii) * 0.8, dy = (j - jj) * 1.3, dz = (k - kk) * 2.5;
                best = std::min(best, dx * dx + dy * dy + dz * dz);
              }
        ASSERT_NEAR(d.At(i, j, k), best, 1e-3) << i << " " << j << " " << k;
      }
}

// NMI is the engine's (UnitTests/Engine/ImageSimilarityTests.cpp); on random images here.
TEST(ImageMetrics, MaeAndNmiOfKnownPairs)
{
  Geometry g = Grid(32, 32, 8);
  Image a(g), shifted(g), noise(g);
  Random random(3);
  for (size_t v = 0; v < a.voxels.size(); v++)
  {
    a.voxels[v] = static_cast<float>(random.Uniform(-900, 900));
    shifted.voxels[v] = a.voxels[v] + 10;
    noise.voxels[v] = static_cast<float>(random.Uniform(-900, 900));
  }
  Mask all(g, 1);
  EXPECT_EQ(MeanAbsoluteError(a, a, all), 0);
  EXPECT_NEAR(MeanAbsoluteError(a, shifted, all), 10, 1e-4);
  EXPECT_LT(NormalisedMutualInformation(a, noise, all), 0.3);  // finite-sample bias of 4096 bins
  EXPECT_TRUE(std::isnan(MeanAbsoluteError(a, a, Mask(g, 0))));
}

TEST(Fft, AnyLengthMatchesTheDefinition)
{
  const int n = 12;
  std::vector<std::complex<double>> x(n), X(n);
  for (int j = 0; j < n; j++)
  {
    x[j] = std::complex<double>(std::sin(j * 0.7), std::cos(j * 1.3));
  }
  X = x;
  FftAnyLength(X, false);
  for (int k = 0; k < n; k++)
  {
    std::complex<double> sum = 0;
    for (int j = 0; j < n; j++)
    {
      sum += x[j] * std::polar(1.0, -2 * M_PI * j * k / n);
    }
    EXPECT_NEAR(std::abs(X[k] - sum), 0, 1e-9);
  }
  FftAnyLength(X, true);
  for (int j = 0; j < n; j++)
  {
    EXPECT_NEAR(std::abs(X[j] - x[j]), 0, 1e-9);
  }
}

TEST(Fsim, IdenticalIsOneAndDegradationLowersIt)
{
  const int w = 64, h = 60;  // not a power of two along y
  std::vector<double> a = Pattern(w, h, 0);
  EXPECT_NEAR(Fsim(a, a, w, h), 1.0, 1e-12);
  double shiftedOne = Fsim(a, Pattern(w, h, 1), w, h);
  double shiftedFour = Fsim(a, Pattern(w, h, 4), w, h);
  EXPECT_LT(shiftedOne, 1.0);
  EXPECT_LT(shiftedFour, shiftedOne);
  EXPECT_GT(shiftedFour, 0.3);
  std::vector<double> flat(a.size(), 100.0);
  EXPECT_TRUE(std::isnan(Fsim(flat, flat, w, h)));
}

TEST(Fsim, PerSliceStatistics)
{
  Geometry g = Grid(64, 64, 3);
  Image a(g), b(g);
  for (int k = 0; k < 3; k++)
  {
    std::vector<double> pa = Pattern(64, 64, 0), pb = Pattern(64, 64, k == 1 ? 3 : 0);
    for (size_t p = 0; p < pa.size(); p++)
    {
      a.voxels[k * pa.size() + p] = static_cast<float>(pa[p] * 4 - 500);
      b.voxels[k * pa.size() + p] = static_cast<float>(pb[p] * 4 - 500);
    }
  }
  Mask all(g, 1);
  FsimStats same = FsimPerSlice(a, a, all);
  EXPECT_EQ(same.slices, 3);
  EXPECT_NEAR(same.mean, 1.0, 1e-12);
  EXPECT_NEAR(same.std, 0.0, 1e-6);
  FsimStats one = FsimPerSlice(a, b, all);
  EXPECT_LT(one.mean, 1.0);
  EXPECT_GT(one.std, 0.0);
  Mask firstSlice = Box(g, {{0, 0, 0}}, {{64, 64, 1}});
  EXPECT_EQ(FsimPerSlice(a, b, firstSlice).slices, 1);
}
