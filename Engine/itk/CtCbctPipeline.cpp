#include "CtCbctPipeline.h"

#include "CpuFallback.h"
#include "Exception.h"
#include "FieldOfView.h"
#include "ImageStatistics.h"
#include "MaskErosion.h"
#include "Resampling.h"
#include "backends/BackendFactory.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace disc
{
  namespace
  {
    // Shares of the overall progress; the rigid stage is skipped when disabled.
    constexpr double kRigidShare = 0.15;
    constexpr double kResampleShare = 0.05;

    // Below this share of the CBCT field of view covered by the CT, the pair is refused.
    constexpr double kMinimumOverlap = 0.01;

    // A CBCT is least reliable near the edge of its field of view (truncation bands of
    // thousands of HU, shading): the rigid metric looks only this far (mm) inside it, in-plane
    // and along the slices, unless that leaves less than kMinimumRigidShare of the field of view.
    constexpr double kRigidMarginInPlane = 20.0;
    constexpr double kRigidMarginAlongSlices = 10.0;
    constexpr double kMinimumRigidShare = 0.1;

    size_t CountSet(const Mask& mask)
    {
      size_t count = 0;
      for (uint8_t v : mask.voxels)
      {
        count += v ? 1 : 0;
      }
      return count;
    }

    Mask RigidMetricMask(const Mask& fov)
    {
      const Vec3& spacing = fov.geometry.spacing;
      const double margin[3] = {kRigidMarginInPlane, kRigidMarginInPlane, kRigidMarginAlongSlices};
      std::array<int, 3> radius{};
      for (int a = 0; a < 3; a++)
      {
        radius[a] = static_cast<int>(std::lround(margin[a] / spacing[a]));
      }
      Mask inner = ErodeBox(fov, radius);
      if (CountSet(inner) < kMinimumRigidShare * CountSet(fov))
      {
        return fov;
      }
      return inner;
    }

    // Voxels kept around the valid box, so that the field's smoothing sees its neighbourhood.
    constexpr int kDeformableMargin = 4;

    // The result of a registration on `box` of the CBCT grid, on the whole grid: zero field,
    // the rigidly resampled CT, the CBCT, a = 1 and b = 0 beyond the box.
    RegistrationResult ToFullGrid(RegistrationResult boxed, const IndexBox& box, const Image& cbct,
                                  const Image& moving)
    {
      RegistrationResult full = std::move(boxed);
      DisplacementField field(cbct.geometry);
      for (int a = 0; a < 3; a++)
      {
        Image component(full.field.geometry);
        component.voxels = std::move(full.field.axis[a]);
        Image whole(cbct.geometry, 0.0f);
        Paste(component, box, whole);
        field.axis[a] = std::move(whole.voxels);
      }
      full.field = std::move(field);
      auto expand = [&](Image& part, Image whole) {
        Paste(part, box, whole);
        part = std::move(whole);
      };
      expand(full.deformedMoving, moving);
      expand(full.correctedFixed, cbct);
      expand(full.a, Image(cbct.geometry, 1.0f));
      expand(full.b, Image(cbct.geometry, 0.0f));
      return full;
    }

    double SecondsSince(std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
  }

  DisplacementField CtCbctResult::CompositeField() const
  {
    return ComposeRigidAfterField(rigid.transform, registration.field);
  }

  CtCbctPipeline::CtCbctPipeline(const RegistrationParams& params) :
    params_(params)
  {
    params_.Validate();
  }

  void CtCbctPipeline::SetLogSink(LogSink sink)
  {
    log_ = std::move(sink);
  }

  void CtCbctPipeline::SetProgressCallback(PipelineProgressCallback callback)
  {
    progress_ = std::move(callback);
  }

  void CtCbctPipeline::SetCancelFlag(const std::atomic<bool>* cancel)
  {
    cancel_ = cancel;
  }

  void CtCbctPipeline::Log(LogLevel level, const std::string& message) const
  {
    if (log_)
    {
      log_(level, message);
    }
  }

  void CtCbctPipeline::Report(const std::string& stage, double fraction, int level, int iteration) const
  {
    if (progress_)
    {
      PipelineProgress p;
      p.stage = stage;
      p.fraction = std::clamp(fraction, 0.0, 1.0);
      p.level = level;
      p.iteration = iteration;
      progress_(p);
    }
  }

  CtCbctResult CtCbctPipeline::Run(const Image& ct, const Image& cbct)
  {
    const auto start = std::chrono::steady_clock::now();
    ct.geometry.Validate("CT");
    cbct.geometry.Validate("CBCT");
    if (ct.voxels.size() != ct.geometry.VoxelCount() || cbct.voxels.size() != cbct.geometry.VoxelCount())
    {
      throw Exception(ErrorKind::BadInput, "the voxel count of an image does not match its size");
    }

    CtCbctResult result;
    const Mask fov = EstimateCbctFieldOfView(cbct, params_.cbctPaddingValue);
    const double rigidShare = params_.rigid.enabled ? kRigidShare : 0.0;
    if (params_.rigid.enabled)
    {
      RigidObservers observers;
      observers.log = log_;
      observers.cancel = cancel_;
      observers.progress = [&](double fraction, int level, int iteration) {
        Report("rigid", rigidShare * fraction, level, iteration);
      };
      const Mask metricMask = RigidMetricMask(fov);
      result.rigid = RegisterRigid(cbct, &metricMask, ct, params_.rigid, observers);
    }
    else
    {
      result.rigid.initialization = "disabled";
      Log(LogLevel::Info, "rigid pre-alignment disabled: the CT is used in the CBCT's frame as it is");
    }

    Report("resample", rigidShare, 0, 0);
    const auto resampleStart = std::chrono::steady_clock::now();
    const Image moving = ResampleRigid(ct, cbct.geometry, result.rigid.transform);
    const Mask coverage = CoverageMask(ct.geometry, cbct.geometry, result.rigid.transform);
    result.valid = Mask(cbct.geometry, 0);
    for (size_t n = 0; n < result.valid.voxels.size(); n++)
    {
      result.valid.voxels[n] = (fov.voxels[n] && coverage.voxels[n]) ? 1 : 0;
    }
    const size_t fovCount = CountSet(fov);
    const size_t validCount = CountSet(result.valid);
    result.resampleSeconds = SecondsSince(resampleStart);
    const double overlap = fovCount ? static_cast<double>(validCount) / static_cast<double>(fovCount) : 0.0;
    std::ostringstream line;
    line << "the CT covers " << 100.0 * overlap << "% of the CBCT field of view (" << validCount << " voxels)";
    Log(LogLevel::Info, line.str());
    if (overlap < kMinimumOverlap)
    {
      throw Exception(ErrorKind::BadInput, "the CT and the CBCT do not overlap (" + line.str() + ")");
    }

    const double dirStart = rigidShare + kResampleShare;
    Report("deformable", dirStart, params_.levels - 1, 0);
    auto backend = CreateBackend(params_.device, log_);
    const RegistrationSetup setup = [&](DeformableRegistration& registration) {
      registration.SetLogSink(log_);
      registration.SetCancelFlag(cancel_);
      registration.SetProgressCallback([&](const ProgressInfo& info) {
        Report("deformable", dirStart + (1.0 - dirStart) * info.fraction, info.level,
               info.iteration);
      });
    };
    // The deformable stage runs on the bounding box of the valid voxels only (a CBCT's field of
    // view may fill a small part of its grid); outside it there is no force and no correction.
    const IndexBox box = Grown(BoundingBox(result.valid), kDeformableMargin, cbct.geometry);
    const Image boxFixed = Crop(cbct, box);
    const Image boxMoving = Crop(moving, box);
    const Mask boxValid = Crop(result.valid, box);
    RegistrationInputs inputs;
    inputs.fixed = &boxFixed;
    inputs.moving = &boxMoving;
    inputs.valid = &boxValid;
    result.registration = ToFullGrid(
      RegisterWithCpuFallback(params_, *backend, inputs, log_, setup), box, cbct, moving);

    const float outside = *std::min_element(ct.voxels.begin(), ct.voxels.end());
    result.deformedCt = ResampleThroughField(ct, result.CompositeField(), outside);
    result.seconds = SecondsSince(start);
    Report("deformable", 1.0, 0, 0);
    return result;
  }
}
