#include "SoftTissueMatch.h"

#include "InPlaneBlocks.h"
#include "IndexBox.h"
#include "MaskErosion.h"
#include "PointwiseMath.h"
#include "Resampling.h"
#include "backends/cpu/CpuSeparable.h"

#include <algorithm>
#include <array>
#include <thread>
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

    // Local correlation of the fixed image with each moving image at every voxel (windows of
    // `radius`), and the fixed image's local variance, from box sums (three for the fixed
    // image, three per moving one).
    struct LocalCorrelations
    {
      std::vector<double> fixedVariance;
      std::vector<std::vector<double>> correlation;  // per moving image
    };
    LocalCorrelations Correlate(const Image& fixed, const std::vector<const Image*>& moving,
                                const std::array<int, 3>& radius)
    {
      const size_t n = fixed.voxels.size();
      // sums[0..2]: count, fixed, fixed^2; then per moving image: moving, moving^2, moving x fixed.
      std::vector<std::vector<double>> sums(3 + 3 * moving.size(), std::vector<double>(n));
      for (size_t v = 0; v < n; v++)
      {
        const double y = fixed.voxels[v];
        sums[0][v] = 1;
        sums[1][v] = y;
        sums[2][v] = y * y;
        for (size_t m = 0; m < moving.size(); m++)
        {
          const double x = moving[m]->voxels[v];
          sums[3 + 3 * m][v] = x;
          sums[4 + 3 * m][v] = x * x;
          sums[5 + 3 * m][v] = x * y;
        }
      }
      const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      std::vector<double> boxed(n), scratch(n);
      for (auto& sum : sums)
      {
        BoxSum3D(sum, boxed, scratch, fixed.geometry.size, radius, threads);
        std::swap(sum, boxed);
      }
      LocalCorrelations out{std::vector<double>(n), std::vector<std::vector<double>>(moving.size(), std::vector<double>(n))};
      for (size_t v = 0; v < n; v++)
      {
        const double count = sums[0][v];
        const double meanFixed = sums[1][v] / count;
        const double vb = sums[2][v] / count - meanFixed * meanFixed;
        out.fixedVariance[v] = vb;
        for (size_t m = 0; m < moving.size(); m++)
        {
          const double meanMoving = sums[3 + 3 * m][v] / count;
          const double va = sums[4 + 3 * m][v] / count - meanMoving * meanMoving;
          const double cov = sums[5 + 3 * m][v] / count - meanMoving * meanFixed;
          out.correlation[m][v] =
            cov / std::sqrt((std::max(va, 0.0) + kVarianceFloor) * (std::max(vb, 0.0) + kVarianceFloor));
        }
      }
      return out;
    }

    // The CT at transform(x) for every voxel x of `grid`, trilinear (ITK's resampler costs more
    // than the whole comparison on this grid).
    Image SampleCt(const Image& ct, const Geometry& grid, const RigidTransform& transform)
    {
      Image out(grid);
      const auto& n = ct.geometry.size;
      for (int k = 0; k < grid.size[2]; k++)
        for (int j = 0; j < grid.size[1]; j++)
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 c = ct.geometry.PointToIndex(transform.Apply(grid.IndexToPoint({{double(i), double(j), double(k)}})));
            out.At(i, j, k) = SampleTrilinear(ct.voxels.data(), n[0], n[1], n[2], static_cast<float>(c[0]),
                                              static_cast<float>(c[1]), static_cast<float>(c[2]));
          }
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
    const IndexBox box = BoundingBox(region);
    const Image cbctBox = Crop(cbct, box);
    const int f = Voxels(kGridSpacingMm, cbct.geometry.spacing[0]);
    const Image fixed = InPlaneBlockMeans(cbctBox, f);
    const Geometry& grid = fixed.geometry;
    const std::array<int, 3> radius{{Voxels(kWindowRadiusInPlaneMm, grid.spacing[0]),
                                     Voxels(kWindowRadiusInPlaneMm, grid.spacing[1]),
                                     Voxels(kWindowRadiusAlongSlicesMm, grid.spacing[2])}};
    // Windows wholly inside the region (one that reaches padding matches nothing).
    const Mask inRegion = ErodeBox(InPlaneBlocksAllSet(Crop(region, box), f), radius);

    const RigidTransform identity;
    const Image delivered = SampleCt(ct, grid, identity);
    const Image moved = SampleCt(ct, grid, rigid);
    const Mask coveredDelivered = CoverageMask(ct.geometry, grid, identity);
    const Mask coveredRigid = CoverageMask(ct.geometry, grid, rigid);
    const Mask softDelivered = FarFromBone(delivered, radius);
    const Mask softRigid = FarFromBone(moved, radius);
    const LocalCorrelations local = Correlate(fixed, {&delivered, &moved}, radius);
    const std::vector<double>& cbctVariance = local.fixedVariance;
    const std::vector<double>& nccDelivered = local.correlation[0];
    const std::vector<double>& nccRigid = local.correlation[1];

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
