#include "Registration.h"

#include "Exception.h"
#include "Pyramid.h"
#include "StoppingRule.h"
#include "backends/cpu/CpuParallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace disc
{
  namespace
  {
    using Clock = std::chrono::steady_clock;

    double SecondsSince(Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    void CheckInputs(const RegistrationInputs& inputs)
    {
      if (!inputs.fixed || !inputs.moving || !inputs.valid)
      {
        throw Exception(ErrorKind::Internal, "registration inputs are missing");
      }
      inputs.fixed->geometry.Validate("CBCT");
      const size_t n = inputs.fixed->geometry.VoxelCount();
      if (inputs.fixed->voxels.size() != n)
      {
        throw Exception(ErrorKind::BadInput, "CBCT: voxel count does not match its size");
      }
      if (!inputs.moving->geometry.SameGridAs(inputs.fixed->geometry) ||
          inputs.moving->voxels.size() != n)
      {
        throw Exception(ErrorKind::BadInput, "the CT must be resampled onto the CBCT grid first");
      }
      if (!inputs.valid->geometry.SameGridAs(inputs.fixed->geometry) ||
          inputs.valid->voxels.size() != n)
      {
        throw Exception(ErrorKind::BadInput, "the valid-voxel mask is not on the CBCT grid");
      }
      if (std::none_of(inputs.valid->voxels.begin(), inputs.valid->voxels.end(),
                       [](uint8_t v) { return v != 0; }))
      {
        throw Exception(ErrorKind::BadInput,
                        "the CT and the CBCT share no voxel with data: nothing to register");
      }
    }

    // The input CBCT where no voxel is valid, the correction elsewhere; on all cores: at
    // 512x512x136 one core took a few tens of milliseconds after the levels.
    void KeepInputOutsideValid(const Image& fixed, const Mask& valid, Image& corrected)
    {
      ParallelFor(static_cast<int64_t>(fixed.voxels.size()), HardwareThreads(), [&](int64_t v) {
        if (!valid.voxels[v])
        {
          corrected.voxels[v] = fixed.voxels[v];
        }
      });
    }

    // Share of the work done by each level, by voxel count (iterations cost about the same).
    std::vector<double> LevelWeights(const Geometry& full, int levels)
    {
      std::vector<double> weights(levels);
      double total = 0;
      for (int level = 0; level < levels; level++)
      {
        weights[level] = static_cast<double>(LevelGeometry(full, LevelShrink(level)).VoxelCount());
        total += weights[level];
      }
      for (auto& w : weights)
      {
        w /= total;
      }
      return weights;
    }
  }

  double GlobalMeanShift(IBackend& backend)
  {
    const std::array<double, 2> means = backend.ValidMeans();
    return means[1] - means[0];
  }

  DeformableRegistration::DeformableRegistration(const RegistrationParams& params,
                                                 IBackend& backend) :
    params_(params),
    backend_(backend)
  {
    params_.Validate();
  }

  IterationSettings DeformableRegistration::ResolveSettings(RegistrationResult& result) const
  {
    const bool disc = params_.mode == Mode::Disc;
    IterationSettings iteration;
    iteration.correct = disc;
    iteration.force = params_.force;
    iteration.minDifference = static_cast<float>(params_.intensityDifferenceThreshold);
    iteration.smoothingSigma = params_.smoothingSigma;
    iteration.stopWindow = params_.stopWindow;
    iteration.stopEpsilon = params_.stopEpsilon;
    iteration.stopRelative = params_.stopRelative;
    if (!disc)
    {
      return iteration;
    }
    // Thresholds of the mask, measured before DIR.
    result.medianA = backend_.MedianPatchRatio(params_.patchRadius);
    if (!std::isfinite(result.medianA) || result.medianA <= 0)
    {
      throw Exception(ErrorKind::BadInput,
                      "the CBCT has no textured region overlapping the CT: a = STD(CT)/STD(CBCT) "
                      "is undefined everywhere");
    }
    result.hu0 = std::isnan(params_.hu0) ? std::max(2 * std::abs(result.deltaHU), params_.hu0Floor)
                                         : params_.hu0;
    result.aMin = std::isnan(params_.aMin) ? params_.aMinFactor * result.medianA : params_.aMin;
    result.aMax = std::isnan(params_.aMax) ? params_.aMaxFactor * result.medianA : params_.aMax;
    CorrectionSettings& correction = iteration.correction;
    correction.patchRadius = params_.patchRadius;
    correction.fillRadius = params_.fillRadius;
    correction.fillH = static_cast<float>(params_.fillH);
    correction.hu0 = static_cast<float>(result.hu0);
    correction.aMin = static_cast<float>(result.aMin);
    correction.aMax = static_cast<float>(result.aMax);
    return iteration;
  }

  int DeformableRegistration::RunLevel(int level, const Geometry& full, const IterationSettings& settings,
                                       double doneBefore, double weight, RegistrationResult& result,
                                       const RunContext& context) const
  {
    const int shrink = LevelShrink(level);
    const Geometry grid = LevelGeometry(full, shrink);
    backend_.BeginLevel(grid, shrink);
    IterationSettings levelSettings = settings;
    levelSettings.stopWindow = params_.StopWindowOfLevel(level);
    StoppingRule rule(levelSettings.stopWindow, params_.stopEpsilon, params_.stopRelative);
    const int cap = params_.maxIterationsPerLevel;
    int k = 0;
    bool converged = false;
    while (k < cap && !converged)
    {
      context.CheckCancel();
      const std::vector<IterationStats> batch = backend_.RunIterations(levelSettings, cap - k, rule.Recent());
      if (batch.empty() || static_cast<int>(batch.size()) > cap - k)
      {
        throw Exception(ErrorKind::Internal, "back end ran no or too many iterations");
      }
      const double seconds = SecondsSince(start_);
      for (const IterationStats& stats : batch)
      {
        if (converged)
        {
          throw Exception(ErrorKind::Internal, "back end ran past the stopping rule");
        }
        k++;
        IterationRecord record;
        record.level = level;
        record.iteration = k;
        record.l = RelativeUpdate(stats.sumUpdate, stats.sumField);
        if (settings.correct && stats.validCount > 0)
        {
          record.meanA = stats.sumA / stats.validCount;
          record.meanB = stats.sumB / stats.validCount;
          record.maskedFraction = stats.maskedCount / stats.validCount;
          record.fillPasses = stats.fillPasses;
        }
        record.seconds = seconds;
        result.log.push_back(record);
        context.Report(Stage::Deformable, doneBefore + weight * k / cap, level, k);
        converged = rule.AddAndCheck(record.l);
      }
    }
    std::ostringstream s;
    s << "level " << level << " (" << grid.size[0] << "x" << grid.size[1] << "x" << grid.size[2]
      << "): " << k << " iterations";
    context.Log(LogLevel::Info, s.str());
    return k;
  }

  void DeformableRegistration::CollectOutputs(const RegistrationInputs& inputs, RegistrationResult& result) const
  {
    // The field always; the deformed CT of the final field, the corrected CBCT and a and b of
    // the last iteration where the caller wants them (each is a volume to bring to the host).
    const DownloadSet& wanted = inputs.outputs;
    result.field = backend_.DownloadField();
    if (wanted.warped)
    {
      backend_.WarpMoving();
      result.deformedMoving = backend_.DownloadWarped();
    }
    if (wanted.corrected)
    {
      result.correctedFixed = backend_.DownloadCorrected();
      KeepInputOutsideValid(*inputs.fixed, *inputs.valid, result.correctedFixed);
    }
    if (wanted.maps)
    {
      result.a = backend_.DownloadA();
      result.b = backend_.DownloadB();
    }
  }

  RegistrationResult DeformableRegistration::Run(const RegistrationInputs& inputs, const RunContext& context)
  {
    CheckInputs(inputs);
    start_ = Clock::now();
    const Geometry& full = inputs.fixed->geometry;

    RegistrationResult result;
    result.backend = backend_.Name();
    backend_.SetInputs(*inputs.fixed, *inputs.moving, *inputs.valid);
    backend_.ExpectDownloads(inputs.outputs);
    result.deltaHU = params_.globalShift ? GlobalMeanShift(backend_) : 0.0;
    if (result.deltaHU != 0)
    {
      backend_.ShiftFixed(static_cast<float>(result.deltaHU));
    }
    const IterationSettings settings = ResolveSettings(result);
    {
      std::ostringstream s;
      s << "DISC " << ToString(params_.mode) << " on " << result.backend << ": dHU = " << result.deltaHU;
      if (settings.correct)
      {
        s << ", median(a) = " << result.medianA << ", HU0 = " << result.hu0 << ", a in [" << result.aMin << ", "
          << result.aMax << "]";
      }
      context.Log(LogLevel::Info, s.str());
    }

    result.secondsBeforeLevels = SecondsSince(start_);
    const std::vector<double> weights = LevelWeights(full, params_.levels);
    double doneBefore = 0;
    result.iterationsPerLevel.assign(params_.levels, 0);
    result.secondsPerLevel.assign(params_.levels, 0.0);
    for (int level = params_.levels - 1; level >= 0; level--)
    {
      const Clock::time_point levelStart = Clock::now();
      result.iterationsPerLevel[level] =
        RunLevel(level, full, settings, doneBefore, weights[level], result, context);
      result.secondsPerLevel[level] = SecondsSince(levelStart);
      doneBefore += weights[level];
    }

    CollectOutputs(inputs, result);
    result.seconds = SecondsSince(start_);
    context.Report(Stage::Deformable, 1.0, 0, result.iterationsPerLevel[0]);
    return result;
  }
}
