#pragma once
// Where a case's field error lives (per tissue region of the truth's anatomy) and why DISC's mask
// rejects voxels (which of eq. 7's conditions), for disc-report.
#include "DiscMaskCensus.h"
#include "FieldMetrics.h"
#include "RegisterCase.h"
#include "SyntheticCase.h"

#include <string>
#include <utility>
#include <vector>

namespace disc
{
  struct RegionErrors
  {
    std::string region;
    size_t voxels = 0;
    std::vector<std::string> methods;
    std::vector<ErrorStats> errors;  // per method, |u - truth| over the region
  };

  struct RegionCensus
  {
    std::string region;
    MaskCensus census;
  };

  struct LevelTrace
  {
    int level = 0;  // 0 = full resolution
    int iterations = 0;
    double firstMaskedFraction = NAN;
    double lastMaskedFraction = NAN;
    double lastL = NAN;  // the stopping rule's l at the level's last iteration
  };

  struct CaseDiagnostics
  {
    double deltaHU = NAN, hu0 = NAN, medianA = NAN, aMin = NAN, aMax = NAN;
    std::vector<RegionCensus> mask;    // "valid" (all of it) first, then the body's tissue regions
    std::vector<LevelTrace> levels;    // coarsest first
    std::vector<RegionErrors> tissues; // the body's tissue regions, then DISC's masked / kept voxels
    Volume<uint8_t> maskReasons;       // DISC's mask at its final field (DiscMaskCensus.h)
  };

  // The mask census and convergence trace of DISC's run `disc` on case `c` (with its warped CT).
  CaseDiagnostics DiagnoseDisc(const SyntheticCase& c, const CaseResult& disc, const RegistrationParams& params);

  // Field errors of each (name, field) per tissue region, appended to `d.tissues`.
  void AddTissueErrors(CaseDiagnostics& d, const SyntheticCase& c,
                       const std::vector<std::pair<std::string, const DisplacementField*>>& fields);
}
