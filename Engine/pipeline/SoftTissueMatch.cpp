#include "SoftTissueMatch.h"

#include "InPlaneBlocks.h"
#include "IndexBox.h"
#include "MaskErosion.h"
#include "PointwiseMath.h"

#include <algorithm>
#include <array>
#include <vector>

namespace disc
{
  namespace
  {
    constexpr double kGridSpacingMm = 2.0;         // in-plane spacing of the scoring grid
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

    // Sums over the window [i - r, i + r] along `axis` (clipped at the grid), in place.
    void BoxSumAlong(std::vector<double>& values, const std::array<int, 3>& size, int axis, int r)
    {
      const size_t stride = axis == 0 ? 1 : axis == 1 ? size[0] : static_cast<size_t>(size[0]) * size[1];
      const int n = size[axis];
      const size_t lines = values.size() / n;
      std::vector<double> prefix(n + 1);
      for (size_t line = 0; line < lines; line++)
      {
        // The line's first voxel: `line` counts the voxels of the other two axes.
        const size_t below = line % stride, above = line / stride;
        const size_t first = below + above * stride * n;
        prefix[0] = 0;
        for (int i = 0; i < n; i++)
        {
          prefix[i + 1] = prefix[i] + values[first + i * stride];
        }
        for (int i = 0; i < n; i++)
        {
          values[first + i * stride] = prefix[std::min(n, i + r + 1)] - prefix[std::max(0, i - r)];
        }
      }
    }

    void BoxSum(std::vector<double>& values, const std::array<int, 3>& size, const std::array<int, 3>& radius)
    {
      for (int a = 0; a < 3; a++)
      {
        BoxSumAlong(values, size, a, radius[a]);
      }
    }

    // Local correlation of `a` and `b` at every voxel (windows of `radius`); `bVariance`, when
    // given, receives b's local variance.
    std::vector<double> LocalCorrelation(const Image& a, const Image& b, const std::array<int, 3>& radius,
                                         std::vector<double>* bVariance = nullptr)
    {
      const size_t n = a.voxels.size();
      std::vector<double> sa(n), sb(n), saa(n), sbb(n), sab(n), count(n, 1.0);
      for (size_t v = 0; v < n; v++)
      {
        const double x = a.voxels[v], y = b.voxels[v];
        sa[v] = x;
        sb[v] = y;
        saa[v] = x * x;
        sbb[v] = y * y;
        sab[v] = x * y;
      }
      for (auto* s : {&sa, &sb, &saa, &sbb, &sab, &count})
      {
        BoxSum(*s, a.geometry.size, radius);
      }
      std::vector<double> correlation(n);
      for (size_t v = 0; v < n; v++)
      {
        const double m = count[v];
        const double va = saa[v] / m - (sa[v] / m) * (sa[v] / m);
        const double vb = sbb[v] / m - (sb[v] / m) * (sb[v] / m);
        const double cov = sab[v] / m - (sa[v] / m) * (sb[v] / m);
        correlation[v] = cov / std::sqrt((std::max(va, 0.0) + kVarianceFloor) * (std::max(vb, 0.0) + kVarianceFloor));
        if (bVariance)
        {
          (*bVariance)[v] = vb;
        }
      }
      return correlation;
    }

    // The CT at transform(x) for every voxel x of `grid` (trilinear), and where that lies inside the
    // CT's extent.
    struct Sampled
    {
      Image ct;
      Mask covered;
    };
    Sampled SampleCt(const Image& ct, const Geometry& grid, const RigidTransform& transform)
    {
      Sampled out{Image(grid), Mask(grid, 0)};
      const auto& n = ct.geometry.size;
      for (int k = 0; k < grid.size[2]; k++)
        for (int j = 0; j < grid.size[1]; j++)
          for (int i = 0; i < grid.size[0]; i++)
          {
            const Vec3 c = ct.geometry.PointToIndex(transform.Apply(grid.IndexToPoint({{double(i), double(j), double(k)}})));
            const size_t v = grid.Index(i, j, k);
            out.ct.voxels[v] = SampleTrilinear(ct.voxels.data(), n[0], n[1], n[2], static_cast<float>(c[0]),
                                               static_cast<float>(c[1]), static_cast<float>(c[2]));
            bool inside = true;
            for (int a = 0; a < 3; a++)
            {
              inside = inside && c[a] >= -0.5 && c[a] <= n[a] - 0.5;
            }
            out.covered.voxels[v] = inside ? 1 : 0;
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

    const Sampled delivered = SampleCt(ct, grid, RigidTransform());
    const Sampled moved = SampleCt(ct, grid, rigid);
    const Mask softDelivered = FarFromBone(delivered.ct, radius);
    const Mask softRigid = FarFromBone(moved.ct, radius);
    std::vector<double> cbctVariance(fixed.voxels.size());
    const std::vector<double> nccDelivered = LocalCorrelation(delivered.ct, fixed, radius, &cbctVariance);
    const std::vector<double> nccRigid = LocalCorrelation(moved.ct, fixed, radius);

    std::vector<size_t> candidates;
    for (size_t v = 0; v < inRegion.voxels.size(); v++)
    {
      if (inRegion.voxels[v] && delivered.covered.voxels[v] && moved.covered.voxels[v] && softDelivered.voxels[v] &&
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
