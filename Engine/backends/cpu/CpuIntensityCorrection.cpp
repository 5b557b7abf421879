#include "CpuSteps.h"

#include "../../PointwiseMath.h"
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

    // Eq. 8-10, one Jacobi pass over the candidates: every one with known neighbours in T takes
    // their intensity-weighted average (the plain average if every weight underflows).
    void FillPass(CpuLevel& level, const CorrectionSettings& settings, int threads)
    {
      const auto& size = level.grid.size;
      const size_t nx = size[0], slice = nx * size[1];
      const float invH2 = 1.0f / (settings.fillH * settings.fillH);
      const uint8_t* state = level.fillState.data();
      const float* fixed = level.fixed.data();
      const float* a = level.a.data();
      const float* b = level.b.data();
      // The cost of a candidate varies with its known neighbours: dynamic chunks balance it.
      ParallelForDynamic(static_cast<int64_t>(level.unknown.size()), threads, [&](int64_t e) {
        const size_t centre = level.unknown[e];
        const Neighbourhood t = NeighbourhoodOf(centre, size, settings.fillRadius);
        const float sCentre = fixed[centre];
        float sumW = 0, sumWA = 0, sumWB = 0, sumA = 0, sumB = 0;
        int known = 0;
        for (int z = t.z0; z <= t.z1; z++)
        {
          for (int y = t.y0; y <= t.y1; y++)
          {
            const size_t row = z * slice + y * nx;
            for (size_t n = row + t.x0; n <= row + t.x1; n++)
            {
              if (state[n] != FillState_Known) continue;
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
        level.filled[e] = known > 0;
        if (known > 0)
        {
          level.newA[e] = sumW > 0 ? sumWA / sumW : sumA / known;
          level.newB[e] = sumW > 0 ? sumWB / sumW : sumB / known;
        }
      });
    }

    // The next pass's candidates: the unknown voxels in T of a voxel the last pass filled (no
    // other unknown voxel has gained a known neighbour), each once and in index order. T is
    // symmetric, so the same list comes from either side: from the neighbourhoods of the voxels
    // just filled, or by looking for one of them in the neighbourhood of each voxel still
    // unknown (in parallel); whichever side has fewer voxels is searched.
    void NextCandidates(CpuLevel& level, const std::array<int, 3>& r, int threads)
    {
      const auto& size = level.grid.size;
      const size_t nx = size[0], slice = nx * size[1];
      uint8_t* state = level.fillState.data();
      auto& pending = level.pending;
      pending.erase(std::remove_if(pending.begin(), pending.end(),
                                   [&](uint32_t v) { return state[v] != FillState_Unknown; }),
                    pending.end());
      level.remaining.clear();
      if (pending.size() < level.newlyKnown.size())
      {
        for (uint32_t v : level.newlyKnown)
        {
          state[v] = FillState_JustFilled;
        }
        ParallelForDynamic(static_cast<int64_t>(pending.size()), threads, [&](int64_t e) {
          const Neighbourhood t = NeighbourhoodOf(pending[e], size, r);
          bool reached = false;
          for (int z = t.z0; z <= t.z1 && !reached; z++)
          {
            for (int y = t.y0; y <= t.y1 && !reached; y++)
            {
              const size_t row = z * slice + y * nx;
              for (size_t n = row + t.x0; n <= row + t.x1 && !reached; n++)
              {
                reached = state[n] == FillState_JustFilled;
              }
            }
          }
          level.filled[e] = reached;
        });
        for (size_t e = 0; e < pending.size(); e++)
        {
          if (level.filled[e])
          {
            level.remaining.push_back(pending[e]);
          }
        }
        for (uint32_t v : level.newlyKnown)
        {
          state[v] = FillState_Known;
        }
      }
      else
      {
        for (uint32_t v : level.newlyKnown)
        {
          const Neighbourhood t = NeighbourhoodOf(v, size, r);
          for (int z = t.z0; z <= t.z1; z++)
          {
            for (int y = t.y0; y <= t.y1; y++)
            {
              const size_t row = z * slice + y * nx;
              for (size_t n = row + t.x0; n <= row + t.x1; n++)
              {
                if (state[n] == FillState_Unknown)
                {
                  state[n] = FillState_Candidate;
                  level.remaining.push_back(static_cast<uint32_t>(n));
                }
              }
            }
          }
        }
        std::sort(level.remaining.begin(), level.remaining.end());
        for (uint32_t v : level.remaining)
        {
          state[v] = FillState_Unknown;
        }
      }
      std::swap(level.unknown, level.remaining);
    }

    // Runs fill passes until every masked voxel has a value or a pass fills nothing; voxels
    // that no known voxel ever reaches get the identity correction (a = 1, b = 0). The first
    // pass looks at every masked voxel, each later one only at the candidates of NextCandidates.
    void FillMasked(CpuLevel& level, const CorrectionSettings& settings, int threads)
    {
      level.unknown.clear();
      for (size_t v = 0; v < level.voxels; v++)
      {
        if (level.fillState[v] == FillState_Unknown)
        {
          level.unknown.push_back(static_cast<uint32_t>(v));
        }
      }
      level.pending = level.unknown;
      size_t unfilled = level.unknown.size();
      level.stats.maskedCount = static_cast<double>(unfilled);
      level.stats.fillPasses = 0;
      while (unfilled > 0)
      {
        level.stats.fillPasses++;
        if (level.unknown.empty())
        {
          break;  // no known voxel reaches the rest: this pass would fill nothing
        }
        FillPass(level, settings, threads);
        level.newlyKnown.clear();
        for (size_t e = 0; e < level.unknown.size(); e++)
        {
          if (level.filled[e])
          {
            const uint32_t v = level.unknown[e];
            level.a[v] = level.newA[e];
            level.b[v] = level.newB[e];
            level.fillState[v] = FillState_Known;
            level.newlyKnown.push_back(v);
          }
        }
        if (level.newlyKnown.empty())
        {
          break;  // no known voxel reaches the rest
        }
        unfilled -= level.newlyKnown.size();
        if (unfilled > 0)
        {
          NextCandidates(level, settings.fillRadius, threads);
        }
      }
      // The voxels no pass reached.
      level.stats.unfilledCount = static_cast<double>(unfilled);
      if (unfilled > 0)
      {
        for (size_t v = 0; v < level.voxels; v++)
        {
          if (level.fillState[v] == FillState_Unknown)
          {
            level.a[v] = 1;
            level.b[v] = 0;
            level.fillState[v] = FillState_Known;
          }
        }
      }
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

    // Eqs. 3-7: a, b and the mask xi.
    ParallelFor(static_cast<int64_t>(level.voxels), threads, [&](int64_t v) {
      level.a[v] = 1;
      level.b[v] = 0;
      if (!level.valid[v])
      {
        level.fillState[v] = FillState_Outside;
        return;
      }
      float a = 1, b = 0;
      const bool patchOk = PatchCoefficients(level.count[v], level.sumM[v], level.sumM2[v],
                                             level.sumS[v], level.sumS2[v], a, b);
      const bool masked = IsMasked(patchOk, a, level.warped[v], level.fixed[v], settings.hu0,
                                   settings.aMin, settings.aMax);
      level.fillState[v] = masked ? FillState_Unknown : FillState_Known;
      if (!masked)
      {
        level.a[v] = a;
        level.b[v] = b;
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
