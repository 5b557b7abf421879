#include "RegisterCase.h"

#include "CpuFallback.h"
#include "Exception.h"
#include "FieldOfView.h"
#include "IndexBox.h"
#include "MaskErosion.h"
#include "Resampling.h"
#include "ResolutionMatch.h"
#include "StructurePropagation.h"
#include "backends/BackendFactory.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

namespace disc
{
  namespace
  {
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
        if (part.voxels.empty())
        {
          return;  // not asked for
        }
        Paste(part, box, whole);
        part = std::move(whole);
      };
      expand(full.deformedMoving, moving);
      expand(full.correctedFixed, cbct);
      expand(full.a, Image(cbct.geometry, 1.0f));
      expand(full.b, Image(cbct.geometry, 0.0f));
      return full;
    }

    using Clock = std::chrono::steady_clock;

    double SecondsSince(Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    RigidResult AlignRigidly(const Image& ct, const Image& cbct, const Mask& fov, const RigidParams& params,
                             const RunContext& context)
    {
      if (!params.enabled)
      {
        RigidResult identity;
        identity.initialization = "disabled";
        context.Log(LogLevel::Info, "rigid pre-alignment disabled: the CT is used in the CBCT's frame as it is");
        return identity;
      }
      const Mask metricMask = RigidMetricMask(fov);
      return RegisterRigid(cbct, &metricMask, ct, params, context);
    }

    // Valid = the CBCT's field of view where the rigidly placed CT has data; refused when the
    // two hardly overlap.
    Mask ValidMask(const Mask& fov, const Geometry& ct, const Geometry& cbct, const RigidTransform& rigid,
                   const RunContext& context)
    {
      const Mask coverage = CoverageMask(ct, cbct, rigid);
      Mask valid(cbct, 0);
      for (size_t n = 0; n < valid.voxels.size(); n++)
      {
        valid.voxels[n] = (fov.voxels[n] && coverage.voxels[n]) ? 1 : 0;
      }
      const size_t fovCount = CountSet(fov);
      const size_t validCount = CountSet(valid);
      const double overlap = fovCount ? static_cast<double>(validCount) / static_cast<double>(fovCount) : 0.0;
      std::ostringstream line;
      line << "the CT covers " << 100.0 * overlap << "% of the CBCT field of view (" << validCount << " voxels)";
      context.Log(LogLevel::Info, line.str());
      if (overlap < kMinimumOverlap)
      {
        throw Exception(ErrorKind::BadInput, "the CT and the CBCT do not overlap (" + line.str() + ")");
      }
      return valid;
    }

    // The deformable stage runs on the bounding box of the valid voxels only (a CBCT's field of
    // view may fill a small part of its grid); outside it there is no force and no correction.
    RegistrationResult RegisterDeformably(const Image& cbct, const Image& moving, const Mask& valid,
                                          const CaseInput& input, const RunContext& context)
    {
      auto backend = CreateBackend(input.params.device, context.GetLogSink());
      const IndexBox box = Grown(BoundingBox(valid), kDeformableMargin, cbct.geometry);
      const Image boxFixed = Crop(cbct, box);
      const Image boxMoving = Crop(moving, box);
      const Mask boxValid = Crop(valid, box);
      RegistrationInputs inputs;
      inputs.fixed = &boxFixed;
      inputs.moving = &boxMoving;
      inputs.valid = &boxValid;
      inputs.outputs = input.outputs;
      return ToFullGrid(RegisterWithCpuFallback(input.params, *backend, inputs, context), box, cbct, moving);
    }

    std::vector<Structure> Propagate(const std::vector<Structure>& structures, const Geometry& ctGrid,
                                     const CaseResult& result, const RunContext& context)
    {
      std::vector<Structure> propagated;
      for (const Structure& s : structures)
      {
        context.CheckCancel();
        context.Report(Stage::Propagation, static_cast<double>(propagated.size()) / structures.size());
        propagated.push_back(PropagateStructure(s, ctGrid, result.registration.field, result.rigid.transform));
      }
      return propagated;
    }
  }

  DisplacementField CaseResult::CompositeField() const
  {
    return ComposeRigidAfterField(rigid.transform, registration.field);
  }

  CaseResult RegisterCase(const CaseInput& input, const RunContext& context)
  {
    if (!input.ct || !input.cbct)
    {
      throw Exception(ErrorKind::Internal, "the case has no CT or no CBCT");
    }
    input.params.Validate();
    const Image& ct = *input.ct;
    const Image& cbct = *input.cbct;
    const Clock::time_point start = Clock::now();
    ct.geometry.Validate("CT");
    cbct.geometry.Validate("CBCT");
    if (ct.voxels.size() != ct.geometry.VoxelCount() || cbct.voxels.size() != cbct.geometry.VoxelCount())
    {
      throw Exception(ErrorKind::BadInput, "the voxel count of an image does not match its size");
    }

    CaseResult result;
    const Mask fov = EstimateCbctFieldOfView(cbct, input.params.cbctPaddingValue);
    result.rigid = AlignRigidly(ct, cbct, fov, input.params.rigid, context);
    result.seconds.Add(Stage::Rigid, result.rigid.seconds);

    context.Report(Stage::Resample, 0);
    Clock::time_point step = Clock::now();
    const bool blur = input.params.ctBlurMm > 0;
    const Image blurred = blur ? MatchCbctResolution(ct, input.params.ctBlurMm) : Image();
    const Image moving = ResampleRigid(blur ? blurred : ct, cbct.geometry, result.rigid.transform);
    result.valid = ValidMask(fov, ct.geometry, cbct.geometry, result.rigid.transform, context);
    result.seconds.Add(Stage::Resample, SecondsSince(step));

    context.Report(Stage::Deformable, 0, input.params.levels - 1, 0);
    step = Clock::now();
    result.registration = RegisterDeformably(cbct, moving, result.valid, input, context);
    const float outside = *std::min_element(ct.voxels.begin(), ct.voxels.end());
    result.deformedCt = ResampleThroughField(ct, result.CompositeField(), outside);
    result.seconds.Add(Stage::Deformable, SecondsSince(step));

    if (input.ctStructures && !input.ctStructures->empty())
    {
      step = Clock::now();
      result.structures = Propagate(*input.ctStructures, ct.geometry, result, context);
      result.seconds.Add(Stage::Propagation, SecondsSince(step));
      context.Report(Stage::Propagation, 1);
    }
    result.totalSeconds = SecondsSince(start);
    return result;
  }
}
