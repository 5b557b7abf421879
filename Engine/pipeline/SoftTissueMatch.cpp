#include "SoftTissueMatch.h"

#include "InPlaneBlocks.h"
#include "IndexBox.h"
#include "MaskErosion.h"
#include "PointwiseMath.h"
#include "Resampling.h"
#include "backends/cpu/CpuParallel.h"
#include "backends/cpu/CpuSeparable.h"

#include <algorithm>
#include <array>
#include <vector>

namespace disc
{
  namespace
  {
    constexpr double kGridSpacingMm = 3.0;         // in-plane spacing of the scoring grid
    constexpr double kWindowRadiusInPlaneMm = 5.0;  // window half-widths
    constexpr double kWindowRadiusAlongSlicesMm = 4.0;
    constexpr float kBoneHu = 250.0f;               // CT bone (and contrast), kept out of every window
    // Added to both variances (HU^2), as SSIM does: a flat window (muscle, fat) scores about 0,
    // not noise divided by noise.
    constexpr double kVarianceFloor = 100.0;
    // A CBCT window with less variance than this (HU^2, a standard deviation of 20 HU) has no
    // structure to match.
    constexpr double kStructureVariance = 400.0;

    int Voxels(double mm, double spacing)
    {
      return std::max(1, static_cast<int>(std::lround(mm / spacing)));
    }

    // The voxels of each window along one axis of n voxels, clipped to the volume.
    std::vector<int> ClippedCounts(int n, int radius)
    {
      std::vector<int> counts(n);
      for (int i = 0; i < n; i++)
      {
        counts[i] = std::min(i + radius, n - 1) - std::max(i - radius, 0) + 1;
      }
      return counts;
    }

    // Local correlation of the fixed image with each moving image at every voxel (windows of
    // `radius`), and the fixed image's local variance, from local means of the images, their
    // squares and products (box sums stored in float: a few arrays that are touched for the first
    // time cost more here than the arithmetic).
    struct LocalCorrelations
    {
      std::vector<float> fixedVariance;
      std::vector<std::vector<float>> correlation;  // per moving image
    };
    LocalCorrelations Correlate(const Image& fixed, const std::vector<const Image*>& moving,
                                const std::array<int, 3>& radius)
    {
      const std::array<int, 3>& size = fixed.geometry.size;
      const size_t n = fixed.voxels.size();
      const int threads = HardwareThreads();
      const std::array<std::vector<int>, 3> counts{
        {ClippedCounts(size[0], radius[0]), ClippedCounts(size[1], radius[1]), ClippedCounts(size[2], radius[2])}};
      std::vector<float> windowVoxels(n);
      ParallelFor(static_cast<int64_t>(n), threads, [&](int64_t v) {
        const int64_t i = v % size[0], j = (v / size[0]) % size[1], k = v / (int64_t(size[0]) * size[1]);
        windowVoxels[v] = static_cast<float>(counts[0][i] * counts[1][j] * counts[2][k]);
      });
      std::vector<float> work(n), scratch(n);
      // out(v) = the mean of value() over the window of v.
      auto localMean = [&](const auto& value, std::vector<float>& out) {
        ParallelFor(static_cast<int64_t>(n), threads, [&](int64_t v) { work[v] = value(v); });
        BoxSum3D(work, out, scratch, size, radius, threads);
        ParallelFor(static_cast<int64_t>(n), threads, [&](int64_t v) { out[v] /= windowVoxels[v]; });
      };
      const std::vector<float>& y = fixed.voxels;
      std::vector<float> meanFixed(n);
      localMean([&](int64_t v) { return y[v]; }, meanFixed);
      LocalCorrelations out{std::vector<float>(n), {}};
      localMean([&](int64_t v) { return y[v] * y[v]; }, out.fixedVariance);
      ParallelFor(static_cast<int64_t>(n), threads,
                  [&](int64_t v) { out.fixedVariance[v] -= meanFixed[v] * meanFixed[v]; });
      std::vector<float> meanMoving(n), meanSquare(n);  // reused for every moving image
      for (const Image* image : moving)
      {
        const std::vector<float>& x = image->voxels;
        localMean([&](int64_t v) { return x[v]; }, meanMoving);
        localMean([&](int64_t v) { return x[v] * x[v]; }, meanSquare);
        std::vector<float> correlation(n);
        localMean([&](int64_t v) { return x[v] * y[v]; }, correlation);
        ParallelFor(static_cast<int64_t>(n), threads, [&](int64_t v) {
          const double mx = meanMoving[v], my = meanFixed[v];
          const double va = meanSquare[v] - mx * mx, vb = out.fixedVariance[v];
          const double cov = correlation[v] - mx * my;
          correlation[v] = static_cast<float>(
            cov / std::sqrt((std::max(va, 0.0) + kVarianceFloor) * (std::max(vb, 0.0) + kVarianceFloor)));
        });
        out.correlation.push_back(std::move(correlation));
      }
      return out;
    }

    // The CT at transform(x) for every voxel x of `grid`, trilinear (ITK's resampler costs more
    // than the whole comparison on this grid).
    Image SampleCt(const Image& ct, const Geometry& grid, const RigidTransform& transform)
    {
      Image out(grid);
      const auto& n = ct.geometry.size;
      const int threads = HardwareThreads();
      ParallelFor(grid.size[2], threads, [&](int64_t k) {
        for (int j = 0; j < grid.size[1]; j++)
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 c = ct.geometry.PointToIndex(transform.Apply(grid.IndexToPoint({{double(i), double(j), double(k)}})));
            out.At(i, j, int(k)) = SampleTrilinear(ct.voxels.data(), n[0], n[1], n[2], static_cast<float>(c[0]),
                                                   static_cast<float>(c[1]), static_cast<float>(c[2]));
          }
      });
      return out;
    }

    Mask FarFromBone(const Image& ctOnGrid, const std::array<int, 3>& radius)
    {
      Mask soft(ctOnGrid.geometry, 0);
      for (size_t v = 0; v < soft.voxels.size(); v++)
      {
        soft.voxels[v] = ctOnGrid.voxels[v] < kBoneHu ? 1 : 0;
      }
      return ErodeBox(soft, radius);
    }
  }

  SoftTissueComparison CompareSoftTissueMatch(const Image& ct, const Image& cbct, const Mask& region,
                                              const RigidTransform& rigid)
  {
    // The CBCT's blocks, cropped to the region's (a crop of the full-resolution CBCT would cost
    // more than the blocks).
    const int f = Voxels(kGridSpacingMm, cbct.geometry.spacing[0]);
    const Mask regionBlocks = InPlaneBlocksAllSet(region, f);
    const IndexBox box = BoundingBox(regionBlocks);
    const Image fixed = Crop(InPlaneBlockMeans(cbct, f), box);
    const Geometry& grid = fixed.geometry;
    const std::array<int, 3> radius{{Voxels(kWindowRadiusInPlaneMm, grid.spacing[0]),
                                     Voxels(kWindowRadiusInPlaneMm, grid.spacing[1]),
                                     Voxels(kWindowRadiusAlongSlicesMm, grid.spacing[2])}};
    // Windows wholly inside the region (one that reaches padding matches nothing).
    const Mask inRegion = ErodeBox(Crop(regionBlocks, box), radius);

    const RigidTransform identity;
    const Image delivered = SampleCt(ct, grid, identity);
    const Image moved = SampleCt(ct, grid, rigid);
    const Mask coveredDelivered = CoverageMask(ct.geometry, grid, identity);
    const Mask coveredRigid = CoverageMask(ct.geometry, grid, rigid);
    const Mask softDelivered = FarFromBone(delivered, radius);
    const Mask softRigid = FarFromBone(moved, radius);
    const LocalCorrelations local = Correlate(fixed, {&delivered, &moved}, radius);
    const std::vector<float>& cbctVariance = local.fixedVariance;
    const std::vector<float>& nccDelivered = local.correlation[0];
    const std::vector<float>& nccRigid = local.correlation[1];

    std::vector<size_t> candidates;
    for (size_t v = 0; v < inRegion.voxels.size(); v++)
    {
      if (inRegion.voxels[v] && coveredDelivered.voxels[v] && coveredRigid.voxels[v] && softDelivered.voxels[v] &&
          softRigid.voxels[v])
      {
        candidates.push_back(v);
      }
    }
    // Flat CBCT windows (inside an organ, inside fat) correlate with nothing under any
    // transform: only the more structured half of the CBCT's windows is scored, none with
    // less variance than kStructureVariance (a choice that depends on neither transform).
    std::vector<double> variances;
    variances.reserve(candidates.size());
    for (size_t v : candidates)
    {
      variances.push_back(cbctVariance[v]);
    }
    SoftTissueComparison comparison;
    if (candidates.empty())
    {
      return comparison;
    }
    std::nth_element(variances.begin(), variances.begin() + variances.size() / 2, variances.end());
    const double threshold = std::max(kStructureVariance, variances[variances.size() / 2]);
    double sumDelivered = 0, sumRigid = 0;
    for (size_t v : candidates)
    {
      if (cbctVariance[v] >= threshold)
      {
        sumDelivered += nccDelivered[v];
        sumRigid += nccRigid[v];
        comparison.points++;
      }
    }
    if (comparison.points)
    {
      comparison.delivered = sumDelivered / comparison.points;
      comparison.rigid = sumRigid / comparison.points;
    }
    return comparison;
  }
}
