#pragma once
// The DISC / demons driver: global HU shift, thresholds measured before DIR, the pyramid, the
// iteration loop with its stopping rule, progress and cancellation. Runs on any IBackend.
#include "Log.h"
#include "Params.h"
#include "Volume.h"
#include "backends/IBackend.h"

#include <atomic>
#include <functional>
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

  struct ProgressInfo
  {
    double fraction = 0;  // 0..1 of the DIR
    int level = 0;
    int iteration = 0;
  };

  using ProgressCallback = std::function<void(const ProgressInfo&)>;

  struct RegistrationInputs
  {
    const Image* fixed = nullptr;   // CBCT, the static image; its grid is the output grid
    const Image* moving = nullptr;  // CT already resampled onto the CBCT grid
    const Mask* valid = nullptr;    // where both have data (CBCT field of view and CT coverage)
  };

  struct RegistrationResult
  {
    DisplacementField field;  // on the CBCT grid, pull convention, into the moving image
    Image deformedMoving;     // the CT deformed onto the CBCT
    Image correctedFixed;     // DISC: a Is + b (HU) where valid, the input CBCT elsewhere
    Image a;                  // DISC: last iteration's maps (1 and 0 outside valid / demons)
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
    std::string backend;
    double seconds = 0;
  };

  // The global mean match of the CBCT to the CT (RegistrationResult::deltaHU): mean moving minus
  // mean fixed over the valid voxels of the inputs `backend` holds.
  double GlobalMeanShift(IBackend& backend);

  class DeformableRegistration
  {
  public:
    DeformableRegistration(const RegistrationParams& params, IBackend& backend);

    void SetLogSink(LogSink sink);
    void SetProgressCallback(ProgressCallback callback);
    // Checked before each batch of iterations (one on the CPU); when it becomes true Run
    // throws Exception(Cancelled).
    void SetCancelFlag(const std::atomic<bool>* cancel);

    RegistrationResult Run(const RegistrationInputs& inputs);

  private:
    void Log(LogLevel level, const std::string& message) const;

    RegistrationParams params_;
    IBackend& backend_;
    LogSink log_;
    ProgressCallback progress_;
    const std::atomic<bool>* cancel_ = nullptr;
  };
}
