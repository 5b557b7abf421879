#include "GaussianKernel.h"
#include "backends/cpu/CpuSeparable.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace disc;

namespace
{
  const std::array<int, 3> kSize{{7, 6, 5}};

  size_t At(int i, int j, int k)
  {
    return (static_cast<size_t>(k) * kSize[1] + j) * kSize[0] + i;
  }

  std::vector<double> Random(size_t n)
  {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1000, 1000);
    std::vector<double> v(n);
    for (auto& x : v) x = u(rng);
    return v;
  }
}

namespace
{
  // The box sum of random values in storage T against a brute-force sum in double.
  template <typename T>
  void ExpectBoxSumsEqualBruteForce(double tolerance)
  {
    const size_t n = static_cast<size_t>(kSize[0]) * kSize[1] * kSize[2];
    const std::vector<double> values = Random(n);
    const std::vector<T> in(values.begin(), values.end());
    std::vector<T> out(n), scratch(n);
    const std::array<int, 3> radius{{1, 2, 1}};
    BoxSum3D(in, out, scratch, kSize, radius, 2);
    for (int k = 0; k < kSize[2]; k++)
      for (int j = 0; j < kSize[1]; j++)
        for (int i = 0; i < kSize[0]; i++)
        {
          double expected = 0;
          for (int z = std::max(0, k - radius[2]); z <= std::min(kSize[2] - 1, k + radius[2]); z++)
            for (int y = std::max(0, j - radius[1]); y <= std::min(kSize[1] - 1, j + radius[1]); y++)
              for (int x = std::max(0, i - radius[0]); x <= std::min(kSize[0] - 1, i + radius[0]); x++)
                expected += static_cast<double>(in[At(x, y, z)]);
          ASSERT_NEAR(out[At(i, j, k)], expected, tolerance) << i << "," << j << "," << k;
        }
  }
}

TEST(BoxSum3D, EqualsBruteForceWithClippedBorders)
{
  ExpectBoxSumsEqualBruteForce<double>(1e-9);
}

// In float storage each of the three passes rounds what it stores: sums of up to 45 values of
// +-1000 (below 2^16, a float step of at most 2^-8) stay within a few steps.
TEST(BoxSum3D, InFloatStorageRoundsOnlyWhatIsStored)
{
  ExpectBoxSumsEqualBruteForce<float>(0.02);
}

TEST(ConvolveAlongAxis, EqualsBruteForceWithClampedBorders)
{
  const size_t n = static_cast<size_t>(kSize[0]) * kSize[1] * kSize[2];
  const std::vector<double> random = Random(n);
  std::vector<float> in(random.begin(), random.end()), out(n);
  const std::vector<float> kernel = {0.1f, 0.2f, 0.4f, 0.2f, 0.1f};
  for (int axis = 0; axis < 3; axis++)
  {
    ConvolveAlongAxis(in.data(), out.data(), kSize, axis, kernel, 2);
    for (int k = 0; k < kSize[2]; k++)
      for (int j = 0; j < kSize[1]; j++)
        for (int i = 0; i < kSize[0]; i++)
        {
          double expected = 0;
          for (int t = -2; t <= 2; t++)
          {
            int p[3] = {i, j, k};
            p[axis] = std::min(std::max(p[axis] + t, 0), kSize[axis] - 1);
            expected += kernel[t + 2] * in[At(p[0], p[1], p[2])];
          }
          ASSERT_NEAR(out[At(i, j, k)], expected, 1e-3);
        }
  }
}

TEST(GaussianKernel, IsNormalisedSymmetricAndThreeSigmaWide)
{
  const std::vector<float> kernel = GaussianKernel(1.5);
  ASSERT_EQ(kernel.size(), 11u);  // radius ceil(4.5) = 5
  EXPECT_NEAR(std::accumulate(kernel.begin(), kernel.end(), 0.0), 1.0, 1e-6);
  for (size_t i = 0; i < kernel.size(); i++)
  {
    EXPECT_FLOAT_EQ(kernel[i], kernel[kernel.size() - 1 - i]);
  }
  EXPECT_NEAR(kernel[6] / kernel[5], std::exp(-0.5 / 2.25), 1e-6);
  EXPECT_EQ(GaussianKernel(0).size(), 1u);
}
