#include "CpuSteps.h"

#include "../../PointwiseMath.h"
#include "BitVolume.h"
#include "CpuParallel.h"
#include "CpuSeparable.h"

#include <algorithm>
#include <utility>

namespace disc
{
  namespace
  {
    // Box sum over valid voxels of value(index).
    template <typename Value>
    void MaskedBoxSum(CpuLevel& level, const std::array<int, 3>& radius, int threads,
                      std::vector<double>& out, const Value& value)
    {
      ParallelFor(static_cast<int64_t>(level.voxels), threads, [&](int64_t v) {
        level.boxInput[v] = level.valid[v] ? value(v) : 0.0;
      });
      BoxSum3D(level.boxInput, out, level.boxScratch, level.grid.size, radius, threads);
    }

    // The neighbourhood T of voxel (i, j, k), clipped to the grid.
    struct Neighbourhood
    {
      int x0, x1, y0, y1, z0, z1;
    };

    Neighbourhood NeighbourhoodOf(size_t v, const std::array<int, 3>& size, const std::array<int, 3>& r)
    {
      const int i = static_cast<int>(v % size[0]);
      const int j = static_cast<int>((v / size[0]) % size[1]);
      const int k = static_cast<int>(v / (static_cast<size_t>(size[0]) * size[1]));
      return {std::max(i - r[0], 0), std::min(i + r[0], size[0] - 1), std::max(j - r[1], 0),
              std::min(j + r[1], size[1] - 1), std::max(k - r[2], 0), std::min(k + r[2], size[2] - 1)};
    }

    // Eq. 8-10, one Jacobi pass over the frontier: every voxel of it takes the intensity-
    // weighted average of its known neighbours in T (the plain average if every weight
    // underflows). No frontier voxel is known, so none of the a, b written here is read in
    // the same pass.
    void FillFrontier(CpuLevel& level, const CorrectionSettings& settings, int threads)
    {
      const auto& size = level.grid.size;
      const size_t nx = size[0], slice = nx * size[1];
      const float invH2 = 1.0f / (settings.fillH * settings.fillH);
      const float* fixed = level.fixed.data();
      float* a = level.a.data();
      float* b = level.b.data();
      // The cost of a voxel varies with its known neighbours: dynamic chunks balance it.
      ParallelForDynamic(static_cast<int64_t>(level.frontierList.size()), threads,
                         [&](int64_t e) {
        const size_t centre = level.frontierList[e];
        const Neighbourhood t = NeighbourhoodOf(centre, size, settings.fillRadius);
        const float sCentre = fixed[centre];
        float sumW = 0, sumWA = 0, sumWB = 0, sumA = 0, sumB = 0;
        int known = 0;
        for (int z = t.z0; z <= t.z1; z++)
        {
          for (int y = t.y0; y <= t.y1; y++)
          {
            const size_t row = z * slice + y * nx;
            for (uint64_t bits = level.known.RowBits(t.x0, t.x1, y, z); bits != 0;
                 bits &= bits - 1)
            {
              const size_t n = row + t.x0 + static_cast<size_t>(__builtin_ctzll(bits));
              const float w = FillWeight(fixed[n], sCentre, invH2);
              sumW += w;
              sumWA += w * a[n];
              sumWB += w * b[n];
              sumA += a[n];
              sumB += b[n];
              known++;
            }
          }
        }
        // known >= 1: the frontier was found from the same known set.
        a[centre] = sumW > 0 ? sumWA / sumW : sumA / known;
        b[centre] = sumW > 0 ? sumWB / sumW : sumB / known;
      });
    }

    // Runs fill passes until every masked voxel has a value or a pass finds nothing to fill.
    // A pass fills its frontier, the unknown voxels with a known voxel in T: the known set
    // dilated by T, intersected with the unknown one, listed in index order. Voxels that no
    // known voxel ever reaches keep the identity correction (a = 1, b = 0) they were given.
    void FillMasked(CpuLevel& level, const CorrectionSettings& settings, int threads)
    {
      size_t unfilled = level.unknown.Count();
      level.stats.maskedCount = static_cast<double>(unfilled);
      level.stats.fillPasses = 0;
      while (unfilled > 0)
      {
        level.stats.fillPasses++;
        level.known.DilateInto(level.frontier, level.dilationScratch, settings.fillRadius,
                               threads);
        level.frontier.IntersectWith(level.unknown);
        level.frontierList.clear();
        level.frontier.ForEach(
          [&](size_t v) { level.frontierList.push_back(static_cast<uint32_t>(v)); });
        if (level.frontierList.empty())
        {
          break;  // no known voxel reaches the rest
        }
        FillFrontier(level, settings, threads);
        level.known.UniteWith(level.frontier);
        level.unknown.Subtract(level.frontier);
        unfilled -= level.frontierList.size();
      }
      level.stats.unfilledCount = static_cast<double>(unfilled);
    }
  }

  void ComputeFixedMoments(CpuLevel& level, const std::array<int, 3>& radius, int threads)
  {
    MaskedBoxSum(level, radius, threads, level.count, [](int64_t) { return 1.0; });
    MaskedBoxSum(level, radius, threads, level.sumS, [&](int64_t v) {
      return static_cast<double>(level.fixed[v]);
    });
    MaskedBoxSum(level, radius, threads, level.sumS2, [&](int64_t v) {
      const double s = level.fixed[v];
      return s * s;
    });
    level.momentsRadius = radius;
  }

  void ComputeMovingMoments(CpuLevel& level, const std::array<int, 3>& radius, int threads)
  {
    MaskedBoxSum(level, radius, threads, level.sumM, [&](int64_t v) {
      return static_cast<double>(level.warped[v]);
    });
    MaskedBoxSum(level, radius, threads, level.sumM2, [&](int64_t v) {
      const double m = level.warped[v];
      return m * m;
    });
  }

  void CorrectIntensity(CpuLevel& level, const CorrectionSettings& settings, int threads)
  {
    if (level.momentsRadius != settings.patchRadius)
    {
      ComputeFixedMoments(level, settings.patchRadius, threads);
    }
    ComputeMovingMoments(level, settings.patchRadius, threads);

    // Eqs. 3-7: a, b and the mask xi; rows in parallel, each owning its words of the sets.
    const auto& size = level.grid.size;
    const size_t nx = size[0];
    level.known.Clear();
    level.unknown.Clear();
    ParallelFor(static_cast<int64_t>(size[1]) * size[2], threads, [&](int64_t row) {
      for (size_t v = row * nx; v < (row + 1) * nx; v++)
      {
        level.a[v] = 1;
        level.b[v] = 0;
        if (!level.valid[v])
        {
          continue;
        }
        float a = 1, b = 0;
        const bool patchOk = PatchCoefficients(level.count[v], level.sumM[v], level.sumM2[v],
                                               level.sumS[v], level.sumS2[v], a, b);
        const bool masked = IsMasked(patchOk, a, level.warped[v], level.fixed[v], settings.hu0,
                                     settings.aMin, settings.aMax);
        if (masked)
        {
          level.unknown.Insert(row, static_cast<int>(v - row * nx));
        }
        else
        {
          level.known.Insert(row, static_cast<int>(v - row * nx));
          level.a[v] = a;
          level.b[v] = b;
        }
      }
    });

    FillMasked(level, settings, threads);

    // S' = a S + b on valid voxels.
    ParallelFor(static_cast<int64_t>(level.voxels), threads, [&](int64_t v) {
      level.corrected[v] = level.valid[v] ? level.a[v] * level.fixed[v] + level.b[v]
                                          : level.fixed[v];
    });
    level.stats.sumA = ParallelSum(static_cast<int64_t>(level.voxels), threads, [&](int64_t v) {
      return level.valid[v] ? static_cast<double>(level.a[v]) : 0.0;
    });
    level.stats.sumB = ParallelSum(static_cast<int64_t>(level.voxels), threads, [&](int64_t v) {
      return level.valid[v] ? static_cast<double>(level.b[v]) : 0.0;
    });
    level.hasCorrection = true;
  }
}
