#include "CpuBackend.h"

#include "../../Exception.h"
#include "../../PointwiseMath.h"
#include "CpuParallel.h"
#include "CpuSteps.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace disc
{
  namespace
  {
    void Allocate(CpuLevel& level, const Geometry& grid, int shrink, int threads)
    {
      level.grid = grid;
      level.shrink = shrink;
      level.voxels = grid.VoxelCount();
      const double k = (grid.spacing[0] * grid.spacing[0] + grid.spacing[1] * grid.spacing[1] +
                        grid.spacing[2] * grid.spacing[2]) / 3.0;
      level.invK = static_cast<float>(1.0 / k);
      const size_t n = level.voxels;
      // A fresh buffer's first writes cost a page fault per page, about as long as the writes
      // themselves (97 bytes a voxel: 0.4 GB at 256x256x68): the buffers are filled one per
      // task, on every thread.
      std::vector<float>* floats[] = {&level.fixed, &level.moving, &level.warped,
                                      &level.corrected, &level.smoothScratch, &level.field[0],
                                      &level.field[1], &level.field[2], &level.a, &level.b};
      std::vector<double>* doubles[] = {&level.count, &level.sumS, &level.sumS2, &level.sumM,
                                        &level.sumM2, &level.boxInput, &level.boxScratch};
      const int floatCount = static_cast<int>(std::size(floats));
      const int doubleCount = static_cast<int>(std::size(doubles));
      ParallelForDynamic(doubleCount + floatCount + 1, threads, [&](int64_t task) {
        if (task < doubleCount)
        {
          doubles[task]->assign(n, 0.0);
        }
        else if (task < doubleCount + floatCount)
        {
          std::vector<float>& buffer = *floats[task - doubleCount];
          buffer.assign(n, &buffer == &level.a ? 1.0f : 0.0f);
        }
        else
        {
          level.valid.assign(n, 0);
        }
      }, 1);
      for (BitVolume* set : {&level.known, &level.unknown, &level.frontier,
                             &level.dilationScratch})
      {
        set->Reset(level.grid.size);
      }
      level.frontierList.clear();
      level.frontierList.reserve(n);
      level.momentsRadius = {{-1, -1, -1}};
      level.hasCorrection = false;
    }
  }

  CpuBackend::CpuBackend(int threads) :
    threads_(threads > 0 ? threads : HardwareThreads())
  {
  }

  std::string CpuBackend::Name() const
  {
    return "cpu";
  }

  void CpuBackend::SetInputs(const Image& fixed, const Image& moving, const Mask& valid)
  {
    const size_t n = fixed.geometry.VoxelCount();
    if (fixed.voxels.size() != n || moving.voxels.size() != n || valid.voxels.size() != n)
    {
      throw Exception(ErrorKind::Internal, "CPU back end: inputs of different sizes");
    }
    fullGrid_ = fixed.geometry;
    ParallelForDynamic(3, threads_, [&](int64_t task) {  // three first-touched copies at once
      if (task == 0) fullFixed_ = fixed.voxels;
      if (task == 1) fullMoving_ = moving.voxels;
      if (task == 2) fullValid_ = valid.voxels;
    }, 1);
    level_ = CpuLevel();
    spareFull_ = CpuLevel();
  }

  std::array<double, 2> CpuBackend::ValidMeans()
  {
    const int64_t n = static_cast<int64_t>(fullFixed_.size());
    const double count = ParallelSum(n, threads_, [&](int64_t v) { return fullValid_[v] ? 1.0 : 0.0; });
    const double fixed = ParallelSum(n, threads_, [&](int64_t v) {
      return fullValid_[v] ? static_cast<double>(fullFixed_[v]) : 0.0;
    });
    const double moving = ParallelSum(n, threads_, [&](int64_t v) {
      return fullValid_[v] ? static_cast<double>(fullMoving_[v]) : 0.0;
    });
    if (count == 0)
    {
      return {{NAN, NAN}};
    }
    return {{fixed / count, moving / count}};
  }

  void CpuBackend::ShiftFixed(float delta)
  {
    ParallelFor(static_cast<int64_t>(fullFixed_.size()), threads_,
                [&](int64_t v) { fullFixed_[v] += delta; });
  }

  double CpuBackend::MedianPatchRatio(const std::array<int, 3>& patchRadius)
  {
    CpuLevel& full = spareFull_;
    Allocate(full, fullGrid_, 1, threads_);
    DownsampleToLevel(fullGrid_, fullFixed_, fullMoving_, fullValid_, full, threads_);
    full.warped = full.moving;
    ComputeFixedMoments(full, patchRadius, threads_);
    ComputeMovingMoments(full, patchRadius, threads_);
    std::vector<float> ratios;
    ratios.reserve(full.voxels);
    for (size_t v = 0; v < full.voxels; v++)
    {
      float a = 0, b = 0;
      if (full.valid[v] && PatchTextured(full.count[v], full.sumM[v], full.sumM2[v]) &&
          PatchCoefficients(full.count[v], full.sumM[v], full.sumM2[v], full.sumS[v],
                            full.sumS2[v], a, b))
      {
        ratios.push_back(a);
      }
    }
    if (ratios.empty())
    {
      return NAN;
    }
    const auto middle = ratios.begin() + (ratios.size() - 1) / 2;
    std::nth_element(ratios.begin(), middle, ratios.end());
    return *middle;
  }

  void CpuBackend::BeginLevel(const Geometry& grid, int shrink)
  {
    CpuLevel previous = std::move(level_);
    const bool reuse = shrink == 1 && spareFull_.voxels == grid.VoxelCount();
    level_ = reuse ? std::move(spareFull_) : CpuLevel();
    spareFull_ = CpuLevel();
    Allocate(level_, grid, shrink, threads_);
    DownsampleToLevel(fullGrid_, fullFixed_, fullMoving_, fullValid_, level_, threads_);
    if (previous.voxels > 0)
    {
      UpsampleField(previous, level_, threads_);
    }
    level_.stats.validCount = ParallelSum(static_cast<int64_t>(level_.voxels), threads_,
                                          [&](int64_t v) { return level_.valid[v] ? 1.0 : 0.0; });
  }

  void CpuBackend::WarpMoving()
  {
    const double validCount = level_.stats.validCount;
    level_.stats = IterationStats();
    level_.stats.validCount = validCount;
    disc::WarpMoving(level_, threads_);
  }

  void CpuBackend::CorrectIntensity(const CorrectionSettings& settings)
  {
    disc::CorrectIntensity(level_, settings, threads_);
  }

  void CpuBackend::UpdateField(ForceType force, bool corrected, float minDifference)
  {
    disc::UpdateField(level_, force, corrected, minDifference, threads_);
  }

  void CpuBackend::SmoothField(double sigmaVoxels)
  {
    disc::SmoothField(level_, sigmaVoxels, threads_);
  }

  IterationStats CpuBackend::ReadStats()
  {
    return level_.stats;
  }

  Image CpuBackend::ToImage(const std::vector<float>& voxels) const
  {
    Image image;
    image.geometry = level_.grid;
    image.voxels = voxels;
    return image;
  }

  DisplacementField CpuBackend::DownloadField()
  {
    DisplacementField field;
    field.geometry = level_.grid;
    ParallelForDynamic(3, threads_, [&](int64_t c) { field.axis[c] = level_.field[c]; }, 1);
    return field;
  }

  Image CpuBackend::DownloadWarped()
  {
    return ToImage(level_.warped);
  }

  Image CpuBackend::DownloadCorrected()
  {
    return ToImage(level_.hasCorrection ? level_.corrected : level_.fixed);
  }

  Image CpuBackend::DownloadA()
  {
    return ToImage(level_.a);
  }

  Image CpuBackend::DownloadB()
  {
    return ToImage(level_.b);
  }

  std::unique_ptr<IBackend> CreateCpuBackend(int threads)
  {
    return std::make_unique<CpuBackend>(threads);
  }
}
