#pragma once
// Timed registrations of a bench case: the engine's driver on a chosen back end, wall time
// from the upload of the inputs to the download of the results.
#include "BenchCase.h"

#include "Params.h"
#include "Registration.h"

#include <string>
#include <vector>

namespace disc
{
  namespace bench
  {
    struct LevelSummary
    {
      int level = 0;
      std::string grid;
      int iterations = 0;
      double msPerIteration = 0;  // the level's wall time over its iterations
    };

    struct RunSummary
    {
      std::string backend;
      std::string mode;
      double wallSeconds = 0;    // median over the repetitions, back-end creation excluded
      double engineSeconds = 0;  // the driver's own count (RegistrationResult::seconds)
      double beforeLevelsSeconds = 0;  // upload, mean match, median(a)
      double afterLevelsSeconds = 0;   // the final warp and the downloads
      double meanTruthErrorMm = 0;  // mean |u - truth| over valid voxels
      std::vector<LevelSummary> levels;  // coarsest first
      RegistrationResult result;         // of the last repetition
    };

    // One untimed warm-up run (module loading, first-touch), then `repeat` timed runs.
    // `cudaGraphs` off: the CUDA back end launches each kernel itself (for comparison).
    // `outputs`: the results downloaded (all of them unless told).
    RunSummary RunRegistration(const BenchCase& c, Mode mode, DeviceChoice device, int repeat,
                               bool cudaGraphs = true, const DownloadSet& outputs = DownloadSet());

    struct FieldDifference
    {
      double maxMm = 0;
      double meanMm = 0;
    };

    FieldDifference CompareFields(const DisplacementField& a, const DisplacementField& b);

#if defined(DISC_BENCH_WITH_ITK)
    // ITK's SymmetricForcesDemonsRegistrationFilter in ITK's multi-resolution framework, with
    // the levels, iterations per level and field smoothing `reference` (a demons run) used, on
    // the CBCT shifted by the engine's global mean match.
    RunSummary RunItkSymmetricDemons(const BenchCase& c, const RunSummary& reference,
                                     double smoothingSigma);
#endif
  }
}
