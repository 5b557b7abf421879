#include "ShadingFlattening.h"

#include "GaussianKernel.h"
#include "backends/cpu/CpuParallel.h"
#include "backends/cpu/CpuSeparable.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace disc
{
  namespace
  {
    // CT values taken as soft tissue: bone and gas carry the mismatches of a misaligned edge,
    // not the CBCT's shading.
    constexpr float kSoftTissueLow = -250.0f;
    constexpr float kSoftTissueHigh = 250.0f;
    // A difference joins the estimate when it is this near the global median (first pass) or
    // the first estimate (second pass), HU.
    constexpr float kFirstPassClip = 400.0f;
    constexpr float kSecondPassClip = 100.0f;

    // The estimate lives on blocks of about sigma / 2: the Gaussian is wide, so a full-resolution
    // convolution would cost seconds for what a coarse grid gives the same.
    struct CoarseGrid
    {
      std::array<int, 3> factor{};
      std::array<int, 3> size{};
      std::array<double, 3> sigmaVoxels{};

      size_t Index(int i, int j, int k) const
      {
        return (static_cast<size_t>(k) * size[1] + j) * size[0] + i;
      }
    };

    CoarseGrid MakeCoarseGrid(const Geometry& fine, double sigmaMm)
    {
      CoarseGrid grid;
      for (int a = 0; a < 3; a++)
      {
        grid.factor[a] = std::max(1, static_cast<int>(sigmaMm / (2 * fine.spacing[a])));
        grid.size[a] = (fine.size[a] + grid.factor[a] - 1) / grid.factor[a];
        grid.sigmaVoxels[a] = sigmaMm / (grid.factor[a] * fine.spacing[a]);
      }
      return grid;
    }

    // Trilinear interpolation of the block-centred `coarse` at fine voxel (i, j, k).
    float Upsample(const CoarseGrid& grid, const std::vector<float>& coarse, int i, int j, int k)
    {
      const int fine[3] = {i, j, k};
      int lo[3], hi[3];
      float t[3];
      for (int a = 0; a < 3; a++)
      {
        const double c = std::clamp((fine[a] + 0.5) / grid.factor[a] - 0.5, 0.0, grid.size[a] - 1.0);
        lo[a] = static_cast<int>(c);
        hi[a] = std::min(lo[a] + 1, grid.size[a] - 1);
        t[a] = static_cast<float>(c - lo[a]);
      }
      float value = 0;
      for (int corner = 0; corner < 8; corner++)
      {
        const int x = corner & 1 ? hi[0] : lo[0];
        const int y = corner & 2 ? hi[1] : lo[1];
        const int z = corner & 4 ? hi[2] : lo[2];
        const float w = (corner & 1 ? t[0] : 1 - t[0]) * (corner & 2 ? t[1] : 1 - t[1]) * (corner & 4 ? t[2] : 1 - t[2]);
        value += w * coarse[grid.Index(x, y, z)];
      }
      return value;
    }

    // The normalised Gaussian of `difference` over the voxels `accepted` takes, on the coarse
    // grid; blocks no accepted voxel reaches get the accepted voxels' mean.
    std::vector<float> SmoothEstimate(const CoarseGrid& grid, const Geometry& fine, const std::vector<float>& difference,
                                      const std::function<bool(size_t)>& accepted, int threads)
    {
      const size_t count = static_cast<size_t>(grid.size[0]) * grid.size[1] * grid.size[2];
      std::vector<float> sum(count, 0.0f), weight(count, 0.0f);
      // One coarse slab per task: no two tasks write the same block.
      ParallelForDynamic(grid.size[2], threads, [&](int64_t cz) {
        const int kEnd = std::min<int>(fine.size[2], (cz + 1) * grid.factor[2]);
        for (int k = cz * grid.factor[2]; k < kEnd; k++)
        {
          for (int j = 0; j < fine.size[1]; j++)
          {
            for (int i = 0; i < fine.size[0]; i++)
            {
              const size_t index = fine.Index(i, j, k);
              if (accepted(index))
              {
                const size_t block = grid.Index(i / grid.factor[0], j / grid.factor[1], static_cast<int>(cz));
                sum[block] += difference[index];
                weight[block] += 1.0f;
              }
            }
          }
        }
      }, 1);
      double totalSum = 0, totalWeight = 0;
      for (size_t b = 0; b < count; b++)
      {
        totalSum += sum[b];
        totalWeight += weight[b];
      }
      const float mean = totalWeight > 0 ? static_cast<float>(totalSum / totalWeight) : 0.0f;
      std::vector<float> scratch(count);
      for (int axis = 0; axis < 3; axis++)
      {
        const std::vector<float> kernel = GaussianKernel(grid.sigmaVoxels[axis]);
        for (std::vector<float>* values : {&sum, &weight})
        {
          ConvolveAlongAxis(values->data(), scratch.data(), grid.size, axis, kernel, threads);
          values->swap(scratch);
        }
      }
      // A block counts as reached when its smoothed weight is at least a thousandth of one
      // block's full share.
      const float reached = 1e-3f * grid.factor[0] * grid.factor[1] * grid.factor[2];
      std::vector<float> estimate(count);
      for (size_t b = 0; b < count; b++)
      {
        estimate[b] = weight[b] >= reached ? sum[b] / weight[b] : mean;
      }
      return estimate;
    }

    // body(v, i, j, k) for each voxel v = (i, j, k) of `fine` that `take` accepts, slices in
    // parallel.
    template <typename Take, typename Body>
    void ForEachVoxelWhere(const Geometry& fine, int threads, const Take& take, const Body& body)
    {
      ParallelFor(fine.size[2], threads, [&](int64_t slice) {
        const int k = static_cast<int>(slice);
        for (int j = 0; j < fine.size[1]; j++)
        {
          for (int i = 0; i < fine.size[0]; i++)
          {
            const size_t v = fine.Index(i, j, k);
            if (take(v))
            {
              body(v, i, j, k);
            }
          }
        }
      });
    }

    float MedianOfSample(std::vector<float> sample)
    {
      if (sample.empty())
      {
        return 0.0f;
      }
      auto middle = sample.begin() + sample.size() / 2;
      std::nth_element(sample.begin(), middle, sample.end());
      return *middle;
    }
  }

  Image FlattenShading(const Image& fixed, const Image& moving, const Mask& valid, double sigmaMm)
  {
    if (sigmaMm <= 0)
    {
      return fixed;
    }
    const Geometry& fine = fixed.geometry;
    const int threads = HardwareThreads();
    const size_t voxels = fine.VoxelCount();
    std::vector<float> difference(voxels);
    ParallelFor(static_cast<int64_t>(voxels), threads,
                [&](int64_t v) { difference[v] = moving.voxels[v] - fixed.voxels[v]; });
    auto softTissue = [&](size_t v) {
      return valid.voxels[v] && moving.voxels[v] >= kSoftTissueLow && moving.voxels[v] <= kSoftTissueHigh;
    };

    // Every 16th soft-tissue voxel is enough for the median that the first pass is clipped at.
    std::vector<float> sample;
    for (size_t v = 0; v < voxels; v += 16)
    {
      if (softTissue(v))
      {
        sample.push_back(difference[v]);
      }
    }
    const float median = MedianOfSample(std::move(sample));
    const CoarseGrid grid = MakeCoarseGrid(fine, sigmaMm);
    const std::vector<float> first = SmoothEstimate(grid, fine, difference, [&](size_t v) {
      return softTissue(v) && std::abs(difference[v] - median) < kFirstPassClip;
    }, threads);
    // The second pass smooths what the first left (twicing): a Gaussian flattens a curved
    // shading and, at the body's edge, averages only the inner side; the residual's own smooth
    // part puts most of that back.
    std::vector<float> residual(voxels, 0.0f);
    ForEachVoxelWhere(fine, threads, softTissue, [&](size_t v, int i, int j, int k) {
      residual[v] = difference[v] - Upsample(grid, first, i, j, k);
    });
    std::vector<float> second = SmoothEstimate(grid, fine, residual, [&](size_t v) {
      return softTissue(v) && std::abs(residual[v]) < kSecondPassClip;
    }, threads);
    for (size_t b = 0; b < second.size(); b++)
    {
      second[b] += first[b];
    }

    Image flattened = fixed;
    std::vector<float> shading(voxels, 0.0f);
    ForEachVoxelWhere(fine, threads, [&](size_t v) { return valid.voxels[v] != 0; },
                      [&](size_t v, int i, int j, int k) { shading[v] = Upsample(grid, second, i, j, k); });
    size_t validCount = 0;
    double shadingSum = 0;
    for (size_t v = 0; v < voxels; v++)
    {
      if (valid.voxels[v])
      {
        validCount++;
        shadingSum += shading[v];
      }
    }
    const float meanShading = validCount > 0 ? static_cast<float>(shadingSum / validCount) : 0.0f;
    ParallelFor(static_cast<int64_t>(voxels), threads, [&](int64_t v) {
      if (valid.voxels[v])
      {
        flattened.voxels[v] += shading[v] - meanShading;
      }
    });
    return flattened;
  }
}
