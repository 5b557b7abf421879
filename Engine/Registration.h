#pragma once
// The DISC / demons driver: global HU shift, thresholds measured before DIR, the pyramid, the
// iteration loop with its stopping rule, progress and cancellation. Runs on any IBackend.
#include "Params.h"
#include "RunContext.h"
#include "Volume.h"
#include "backends/IBackend.h"

#include <chrono>
#include <string>
#include <vector>

namespace disc
{
  // One line of the convergence log (enough to redraw the method's convergence plots).
  struct IterationRecord
  {
    int level = 0;        // pyramid level (0 = full resolution)
    int iteration = 0;    // k, from 1 within the level
    double l = NAN;       // l(k-1) = sum|dr(k)| / sum|r(k-1)|; 0 without update; NaN while
                          // only the field is zero
    double meanA = NAN;   // DISC only
    double meanB = NAN;   // DISC only
    double maskedFraction = NAN;  // share of valid voxels masked by xi (DISC only)
    int fillPasses = 0;
    double seconds = 0;   // since the start of the DIR, when the back end returned this iteration
  };

  struct RegistrationInputs
  {
    const Image* fixed = nullptr;   // CBCT, the static image; its grid is the output grid
    const Image* moving = nullptr;  // CT already resampled onto the CBCT grid
    const Mask* valid = nullptr;    // where both have data (CBCT field of view and CT coverage)
    DownloadSet outputs;            // the results wanted; the others stay empty
  };

  struct RegistrationResult
  {
    DisplacementField field;  // on the CBCT grid, pull convention, into the moving image
    Image deformedMoving;     // the CT deformed onto the CBCT (outputs.warped)
    Image correctedFixed;     // DISC: a Is + b (HU) where valid, the input CBCT elsewhere (outputs.corrected)
    Image a;                  // DISC: last iteration's maps (1 and 0 outside valid / demons) (outputs.maps)
    Image b;
    double deltaHU = 0;       // global shift added to the CBCT
    double hu0 = NAN;         // thresholds used (DISC)
    double medianA = NAN;
    double aMin = NAN;
    double aMax = NAN;
    std::vector<int> iterationsPerLevel;  // index = level
    std::vector<double> secondsPerLevel;  // index = level: from its set-up to its last iteration
    double secondsBeforeLevels = 0;       // inputs' upload, mean match, median(a)
    std::vector<IterationRecord> log;
    std::string backend;      // the device it ran on: "cuda" or "cpu" (IBackend::Name)
    double seconds = 0;
  };

  // The global mean match of the CBCT to the CT (RegistrationResult::deltaHU): mean moving minus
  // mean fixed over the valid voxels of the inputs `backend` holds.
  double GlobalMeanShift(IBackend& backend);

  // The driver of one registration on a back end, split as ITK splits its PDE registrations:
  // the thresholds measured before DIR, the iteration loop of one level (the per-voxel work is
  // the back end's), and the pyramid that runs the levels coarse to fine.
  class DeformableRegistration
  {
  public:
    DeformableRegistration(const RegistrationParams& params, IBackend& backend);

    // Reports Stage::Deformable; checks the context's cancel flag before each batch of
    // iterations (one on the CPU) and throws Exception(Cancelled) once it is raised.
    RegistrationResult Run(const RegistrationInputs& inputs, const RunContext& context);

  private:
    IterationSettings ResolveSettings(RegistrationResult& result) const;
    // Runs one level to its stopping rule or cap, appending to result.log; returns k.
    int RunLevel(int level, const Geometry& full, const IterationSettings& settings, double doneBefore,
                 double weight, RegistrationResult& result, const RunContext& context) const;
    void CollectOutputs(const RegistrationInputs& inputs, RegistrationResult& result) const;

    RegistrationParams params_;
    IBackend& backend_;
    std::chrono::steady_clock::time_point start_;  // of Run: the log's seconds count from it
  };
}
