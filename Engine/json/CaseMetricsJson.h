#pragma once
// What a registration measured, as the job content's "Metrics" shows it: the rigid stage, the
// deformable stage (thresholds, iterations, the valid share) and each structure's contours
// before and after propagation; and the seconds of each stage.
#include "RegisterCase.h"
#include "RunContext.h"

#include <json/value.h>

#include <vector>

namespace disc
{
  // `ctStructures`: the structures the case propagated (null: none were given).
  Json::Value CaseMetricsJson(const CaseResult& result, const std::vector<Structure>* ctStructures);

  // {"rigid": 1.2, "deformable": 3.4, ...} in the order the stages ran.
  Json::Value StageSecondsJson(const StageSeconds& seconds);
}
