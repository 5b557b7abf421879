#include "Registration.h"

#include "Exception.h"
#include "Pyramid.h"
#include "StoppingRule.h"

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

  void DeformableRegistration::SetLogSink(LogSink sink)
  {
    log_ = std::move(sink);
  }

  void DeformableRegistration::SetProgressCallback(ProgressCallback callback)
  {
    progress_ = std::move(callback);
  }

  void DeformableRegistration::SetCancelFlag(const std::atomic<bool>* cancel)
  {
    cancel_ = cancel;
  }

  void DeformableRegistration::Log(LogLevel level, const std::string& message) const
  {
    if (log_)
    {
      log_(level, message);
    }
  }

  RegistrationResult DeformableRegistration::Run(const RegistrationInputs& inputs)
  {
    CheckInputs(inputs);
    const Clock::time_point start = Clock::now();
    const bool disc = params_.mode == Mode::Disc;
    const Geometry& full = inputs.fixed->geometry;

    RegistrationResult result;
    result.backend = backend_.Name();
    backend_.SetInputs(*inputs.fixed, *inputs.moving, *inputs.valid);

    result.deltaHU = params_.globalShift ? GlobalMeanShift(backend_) : 0.0;
    if (result.deltaHU != 0)
    {
      backend_.ShiftFixed(static_cast<float>(result.deltaHU));
    }

    IterationSettings iteration;
    iteration.correct = disc;
    iteration.force = params_.force;
    iteration.minDifference = static_cast<float>(params_.intensityDifferenceThreshold);
    iteration.smoothingSigma = params_.smoothingSigma;
    iteration.stopWindow = params_.stopWindow;
    iteration.stopEpsilon = params_.stopEpsilon;
    if (disc)
    {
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
    }
    {
      std::ostringstream s;
      s << "DISC " << ToString(params_.mode) << " on " << result.backend << ": dHU = "
        << result.deltaHU;
      if (disc)
      {
        s << ", median(a) = " << result.medianA << ", HU0 = " << result.hu0 << ", a in ["
          << result.aMin << ", " << result.aMax << "]";
      }
      Log(LogLevel::Info, s.str());
    }

    result.secondsBeforeLevels = SecondsSince(start);
    const std::vector<double> weights = LevelWeights(full, params_.levels);
    double doneBefore = 0;
    result.iterationsPerLevel.assign(params_.levels, 0);
    result.secondsPerLevel.assign(params_.levels, 0.0);
    for (int level = params_.levels - 1; level >= 0; level--)
    {
      const int shrink = LevelShrink(level);
      const Clock::time_point levelStart = Clock::now();
      backend_.BeginLevel(LevelGeometry(full, shrink), shrink);
      StoppingRule rule(params_.stopWindow, params_.stopEpsilon);
      int k = 0;
      bool converged = false;
      while (k < params_.maxIterationsPerLevel && !converged)
      {
        if (cancel_ && cancel_->load())
        {
          throw Exception(ErrorKind::Cancelled, "registration cancelled");
        }
        const std::vector<IterationStats> batch =
          backend_.RunIterations(iteration, params_.maxIterationsPerLevel - k, rule.Recent());
        if (batch.empty() || static_cast<int>(batch.size()) > params_.maxIterationsPerLevel - k)
        {
          throw Exception(ErrorKind::Internal, "back end ran no or too many iterations");
        }
        const double seconds = SecondsSince(start);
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
          if (disc && stats.validCount > 0)
          {
            record.meanA = stats.sumA / stats.validCount;
            record.meanB = stats.sumB / stats.validCount;
            record.maskedFraction = stats.maskedCount / stats.validCount;
            record.fillPasses = stats.fillPasses;
          }
          record.seconds = seconds;
          result.log.push_back(record);
          if (progress_)
          {
            const double within = static_cast<double>(k) / params_.maxIterationsPerLevel;
            progress_({doneBefore + weights[level] * within, level, k});
          }
          converged = rule.AddAndCheck(record.l);
        }
      }
      result.iterationsPerLevel[level] = k;
      result.secondsPerLevel[level] = SecondsSince(levelStart);
      doneBefore += weights[level];
      std::ostringstream s;
      s << "level " << level << " (" << LevelGeometry(full, shrink).size[0] << "x"
        << LevelGeometry(full, shrink).size[1] << "x" << LevelGeometry(full, shrink).size[2]
        << "): " << k << " iterations";
      Log(LogLevel::Info, s.str());
    }

    // The deformed CT of the final field; a and b of the last iteration.
    backend_.WarpMoving();
    result.field = backend_.DownloadField();
    result.deformedMoving = backend_.DownloadWarped();
    result.correctedFixed = backend_.DownloadCorrected();
    for (size_t v = 0; v < result.correctedFixed.voxels.size(); v++)
    {
      if (!inputs.valid->voxels[v])
      {
        result.correctedFixed.voxels[v] = inputs.fixed->voxels[v];
      }
    }
    result.a = backend_.DownloadA();
    result.b = backend_.DownloadB();
    result.seconds = SecondsSince(start);
    if (progress_)
    {
      progress_({1.0, 0, result.iterationsPerLevel[0]});
    }
    return result;
  }
}
