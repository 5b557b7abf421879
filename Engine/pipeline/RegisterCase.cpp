#include "RegisterCase.h"

#include "CpuFallback.h"
#include "Exception.h"
#include "FieldOfView.h"
#include "IndexBox.h"
#include "MaskErosion.h"
#include "RegionClipping.h"
#include "Resampling.h"
#include "ResolutionMatch.h"
#include "RigidPlausibility.h"
#include "ShadingFlattening.h"
#include "StructurePropagation.h"
#include "backends/BackendFactory.h"
#include "backends/cpu/CpuParallel.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <iomanip>
#include <sstream>

namespace disc
{
  namespace
  {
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

    // Voxels kept around the valid box, so that the field's smoothing sees its neighbourhood.
    constexpr int kDeformableMargin = 4;

    // Structures propagated at once (at most one per hardware thread).
    constexpr int kPropagationsAtOnce = 8;

    // The result of a registration on `box` of the CBCT grid, on the whole grid: zero field,
    // the rigidly resampled CT, the CBCT, a = 1 and b = 0 beyond the box.
    RegistrationResult ToFullGrid(RegistrationResult boxed, const IndexBox& box, const Image& cbct,
                                  const Image& moving)
    {
      RegistrationResult full = std::move(boxed);
      // Each whole-grid image is a new allocation (142 MB at 512x512x136) whose first touch costs
      // about as much as filling it: one task per image, so they are touched on several cores
      // (one after the other they took about 0.3 s of the deformable stage at 512).
      std::vector<std::function<void()>> tasks;
      DisplacementField field;
      field.geometry = cbct.geometry;
      for (int a = 0; a < 3; a++)
      {
        tasks.push_back([&, a]() {
          Image component(full.field.geometry);
          component.voxels = std::move(full.field.axis[a]);
          Image whole(cbct.geometry, 0.0f);
          Paste(component, box, whole);
          field.axis[a] = std::move(whole.voxels);
        });
      }
      auto expand = [&](Image& part, std::function<Image()> wholeImage) {
        if (!part.voxels.empty())  // empty: not asked for
        {
          tasks.push_back([&part, &box, wholeImage]() {
            Image whole = wholeImage();
            Paste(part, box, whole);
            part = std::move(whole);
          });
        }
      };
      expand(full.deformedMoving, [&]() { return moving; });
      expand(full.correctedFixed, [&]() { return cbct; });
      expand(full.a, [&]() { return Image(cbct.geometry, 1.0f); });
      expand(full.b, [&]() { return Image(cbct.geometry, 0.0f); });
      ParallelForDynamic(static_cast<int64_t>(tasks.size()), HardwareThreads(), [&](int64_t t) { tasks[t](); }, 1);
      full.field = std::move(field);
      return full;
    }

    using Clock = std::chrono::steady_clock;

    double SecondsSince(Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    std::string Number(double value)
    {
      std::ostringstream text;
      text << value;
      return text.str();
    }

    std::string Mm(double value)
    {
      std::ostringstream text;
      text << std::fixed << std::setprecision(1) << value << " mm";
      return text.str();
    }

    // A flat image has nothing to register (and a flat CBCT no field of view, every voxel
    // being padding): said so, rather than letting it look like two volumes that do not overlap.
    void RefuseFlat(const Image& image, const char* what)
    {
      const auto [low, high] = std::minmax_element(image.voxels.begin(), image.voxels.end());
      if (*low == *high)
      {
        std::ostringstream line;
        line << "the " << what << " is flat: every voxel is " << *low << ", there is nothing to register";
        throw Exception(ErrorKind::BadInput, line.str());
      }
    }

    // The delivered alignment replaces the rigid result unless that matches the soft tissue
    // better by more than the share `gain`; `comparison` receives both scores.
    void KeepDeliveredUnlessBeaten(const Image& ct, const Image& cbct, const Mask& metricMask, double gain,
                                   RigidResult& rigid, SoftTissueComparison& comparison, const RunContext& context)
    {
      const Clock::time_point start = Clock::now();
      comparison = CompareSoftTissueMatch(ct, cbct, metricMask, rigid.transform);
      rigid.seconds += SecondsSince(start);  // part of the rigid stage
      std::ostringstream line;
      line << "soft-tissue match (local correlation on " << comparison.points << " points): delivered alignment "
           << comparison.delivered << ", rigid result " << comparison.rigid;
      if (comparison.points == 0 || comparison.rigid - comparison.delivered > gain * std::abs(comparison.delivered))
      {
        context.Log(LogLevel::Info, line.str() + ": the rigid result is kept");
        return;
      }
      context.Log(LogLevel::Warning, line.str() + ": the rigid result is discarded, the delivered alignment kept (it "
                                                  "is not beaten by Rigid.SoftTissueGain " + Number(gain) + ")");
      rigid.transform = RigidTransform();
      rigid.initialization = "delivered";
    }

    RigidResult AlignRigidly(const Image& ct, const Image& cbct, const Mask& fov, const RegistrationParams& params,
                             SoftTissueComparison& softTissue, const RunContext& context)
    {
      if (!params.rigid.enabled)
      {
        RigidResult identity;
        identity.initialization = "disabled";
        context.Log(LogLevel::Info, "rigid pre-alignment disabled: the CT is used in the CBCT's frame as it is");
        return identity;
      }
      const Mask metricMask = RigidMetricMask(fov);
      RigidResult rigid = RegisterRigid(cbct, &metricMask, ct, params.rigid, context);
      const RigidCorrection correction = MeasureRigidCorrection(rigid, ct, cbct, metricMask);
      std::ostringstream line;
      line << "rigid correction at the field-of-view centre " << Mm(correction.distanceMm) << " from the "
           << (correction.reference == "identity" ? "shared frame" : "aligned grid centres") << " (start translation "
           << correction.startTranslation[0] << ", " << correction.startTranslation[1] << ", "
           << correction.startTranslation[2] << " mm)";
      // Frames far apart are aligned by where the images are, not by their coordinates: worth a look.
      context.Log(correction.reference == "identity" ? LogLevel::Info : LogLevel::Warning, line.str());
      if (correction.distanceMm > params.plausibility.maxRigidCorrectionMm)
      {
        throw Exception(ErrorKind::BadInput,
                        "implausible rigid result: it moves the centre of the CBCT's field of view " +
                          Mm(correction.distanceMm) + " from the " +
                          (correction.reference == "identity" ? "shared frame" : "aligned grid centres") +
                          ", more than Plausibility.MaxRigidCorrection (" +
                          Number(params.plausibility.maxRigidCorrectionMm) +
                          " mm): are CT and CBCT of the same patient and region?");
      }
      if (params.rigid.keepDelivered && correction.reference == "identity")
      {
        KeepDeliveredUnlessBeaten(ct, cbct, metricMask, params.rigid.softTissueGain, rigid, softTissue, context);
      }
      return rigid;
    }

    // Valid = the CBCT's field of view where the rigidly placed CT has data; refused when the
    // CT covers less than `minimumOverlap` of it.
    Mask ValidMask(const Mask& fov, const Geometry& ct, const Geometry& cbct, const RigidTransform& rigid,
                   double minimumOverlap, const RunContext& context)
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
      if (validCount == 0 || overlap < minimumOverlap)
      {
        std::ostringstream limit;
        limit << 100.0 * minimumOverlap << "%";
        throw Exception(ErrorKind::BadInput,
                        (validCount == 0 ? "the CT and the CBCT do not overlap (" : "the CT and the CBCT hardly overlap (") +
                          line.str() + " after the rigid stage, less than Plausibility.MinimumOverlap " + limit.str() +
                          ")");
      }
      return valid;
    }

    // The valid voxels farther than `marginMm` from the edge of the valid region (FovMargin): the
    // deformable stage's force and correction region. The whole valid region when the band
    // would leave less than kMinimumRigidShare of it.
    Mask ForceRegion(const Mask& valid, double marginMm, const RunContext& context)
    {
      if (marginMm <= 0)
      {
        return valid;
      }
      std::array<int, 3> radius{};
      for (int a = 0; a < 3; a++)
      {
        radius[a] = static_cast<int>(std::lround(marginMm / valid.geometry.spacing[a]));
      }
      // The grid's faces are edges of the field of view too (a CBCT's end slices are its worst).
      // On the valid box the faces that are not the grid's lie outside the valid voxels, so
      // framing them changes nothing.
      Mask framed = valid;
      const auto& n = valid.geometry.size;
#pragma omp parallel for schedule(static)
      for (int k = 0; k < n[2]; k++)
      {
        for (int j = 0; j < n[1]; j++)
        {
          for (int i = 0; i < n[0]; i++)
          {
            if (i == 0 || j == 0 || k == 0 || i == n[0] - 1 || j == n[1] - 1 || k == n[2] - 1)
            {
              framed.voxels[valid.geometry.Index(i, j, k)] = 0;
            }
          }
        }
      }
      Mask inner = ErodeBox(framed, radius);
      const size_t kept = CountSet(inner), all = CountSet(valid);
      if (kept < kMinimumRigidShare * all)
      {
        context.Log(LogLevel::Warning, "FovMargin " + Mm(marginMm) +
                                         " leaves too little of the field of view: the force reaches its edge");
        return valid;
      }
      std::ostringstream line;
      line << "FovMargin " << Mm(marginMm) << ": the force acts on " << 100.0 * kept / all << "% of the valid voxels";
      context.Log(LogLevel::Info, line.str());
      return inner;
    }

    // The deformable stage runs on the bounding box of the valid voxels only (a CBCT's field of
    // view may fill a small part of its grid); outside it there is no force and no correction,
    // and inside it none beyond the FovMargin band (the field reaches the band by the smoothing).
    // The band is eroded on the box too: on the real pair the box is 5% of the grid.
    RegistrationResult RegisterDeformably(const Image& cbct, const Image& moving, const Mask& valid,
                                          const CaseInput& input, BackendInPreparation& preparing,
                                          const RunContext& context)
    {
      const IndexBox box = Grown(BoundingBox(valid), kDeformableMargin, cbct.geometry);
      const Mask boxValid = ForceRegion(Crop(valid, box), input.params.fovMarginMm, context);
      auto backend = preparing.Take(context.GetLogSink());
      const Image boxMoving = Crop(moving, box);
      // Over the engine's own mask, so the dHU it measures is the one it measured before.
      const Image boxFixed = FlattenShading(Crop(cbct, box), boxMoving, boxValid, input.params.shadingSigmaMm);
      RegistrationInputs inputs;
      inputs.fixed = &boxFixed;
      inputs.moving = &boxMoving;
      inputs.valid = &boxValid;
      inputs.outputs = input.outputs;
      return ToFullGrid(RegisterWithCpuFallback(input.params, *backend, inputs, context), box, cbct, moving);
    }

    void Propagate(const std::vector<Structure>& structures, const Geometry& ctGrid, const Mask& fov,
                   CaseResult& result, const RunContext& context)
    {
      const Mask clipRegion = ErodeInPlane(fov);
      PropagationOptions options;
      options.clipRegion = &clipRegion;
      // The structures are independent, and most of each one's time is serial passes over the
      // whole CBCT grid (the longest displacement, the clipping, the contours): a few at once,
      // each on a thread of its own (a batch holds a grid-sized label per structure).
      const size_t count = structures.size();
      const size_t batch = static_cast<size_t>(std::min(HardwareThreads(), kPropagationsAtOnce));
      result.structures.resize(count);
      result.propagation.resize(count);
      for (size_t first = 0; first < count; first += batch)
      {
        context.CheckCancel();
        context.Report(Stage::Propagation, static_cast<double>(first) / count);
        std::vector<std::future<Structure>> running;
        for (size_t s = first; s < std::min(count, first + batch); s++)
        {
          running.push_back(std::async(std::launch::async, [&, s]() {
            return PropagateStructure(structures[s], ctGrid, result.registration.field, result.rigid.transform,
                                      options, &result.propagation[s]);
          }));
        }
        for (size_t s = first; s < first + running.size(); s++)
        {
          result.structures[s] = running[s - first].get();
        }
      }
    }
  }

  DisplacementField CaseResult::CompositeField() const
  {
    return ComposeRigidAfterField(rigid.transform, registration.field);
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

    RefuseFlat(ct, "CT");
    RefuseFlat(cbct, "CBCT");

    CaseResult result;
    BackendInPreparation preparing(input.params.device);  // during the rigid stage
    const Mask fov = EstimateCbctFieldOfView(cbct, input.params.cbctPaddingValue);
    result.rigid = AlignRigidly(ct, cbct, fov, input.params, result.softTissue, context);
    result.seconds.Add(Stage::Rigid, result.rigid.seconds);

    context.Report(Stage::Resample, 0);
    Clock::time_point step = Clock::now();
    const bool blur = input.params.ctBlurMm > 0;
    const Image blurred = blur ? MatchCbctResolution(ct, input.params.ctBlurMm) : Image();
    const Image moving = ResampleRigid(blur ? blurred : ct, cbct.geometry, result.rigid.transform);
    result.valid = ValidMask(fov, ct.geometry, cbct.geometry, result.rigid.transform,
                             input.params.plausibility.minimumOverlap, context);
    result.seconds.Add(Stage::Resample, SecondsSince(step));

    context.Report(Stage::Deformable, 0, input.params.levels - 1, 0);
    step = Clock::now();
    result.registration = RegisterDeformably(cbct, moving, result.valid, input, preparing, context);
    const float outside = *std::min_element(ct.voxels.begin(), ct.voxels.end());
    result.deformedCt = ResampleThroughRigidAndField(ct, result.rigid.transform, result.registration.field, outside);
    result.seconds.Add(Stage::Deformable, SecondsSince(step));

    if (input.ctStructures && !input.ctStructures->empty())
    {
      step = Clock::now();
      Propagate(*input.ctStructures, ct.geometry, fov, result, context);
      result.seconds.Add(Stage::Propagation, SecondsSince(step));
      context.Report(Stage::Propagation, 1);
    }
    result.totalSeconds = SecondsSince(start);
    return result;
  }
}
