#pragma once
// What a registration measured, as the job content's "Metrics" shows it: the rigid stage, the
// deformable stage (thresholds, iterations, the valid share, the convergence log) and each structure's contours
// before and after propagation with the share of its volume in the CBCT's field of view; and
// the seconds of each stage.
#include "RegisterCase.h"
#include "RunContext.h"

#include <json/value.h>

#include <vector>

namespace disc
{
  // `ctStructures`: the structures the case propagated (null: none were given).
  Json::Value CaseMetricsJson(const CaseResult& result, const std::vector<Structure>* ctStructures);

  // The deformable stage's per-iteration log as columns (one entry per iteration, levels coarse
  // to fine): {"Level": [...], "Iteration": [...], "L": [...], "MeanA": [...], "MeanB": [...]},
  // null where a value is undefined (l before the first update, a and b for demons).
  Json::Value ConvergenceJson(const std::vector<IterationRecord>& log);

  // {"rigid": 1.2, "deformable": 3.4, ...} in the order the stages ran.
  Json::Value StageSecondsJson(const StageSeconds& seconds);
}
