#pragma once
// What a registration measured, as the job content's "Metrics" shows it: the rigid stage, the
// deformable stage (thresholds, iterations, the valid share, the convergence log) and each structure's contours
// before and after propagation with the share of its volume in the CBCT's field of view; and
// the seconds of each stage.
#include "CaseSimilarity.h"
#include "RegisterCase.h"
#include "RunContext.h"

#include <json/value.h>

#include <vector>

namespace disc
{
  // `ctStructures`: the structures the case propagated (null: none were given).
  Json::Value CaseMetricsJson(const CaseResult& result, const std::vector<Structure>* ctStructures);

  // Iterations of one level kept in the convergence log: a long run (thousands of iterations)
  // would otherwise make each registry record some 100 KB.
  constexpr size_t kConvergencePointsPerLevel = 50;

  // The deformable stage's per-iteration log as columns (levels coarse to fine):
  // {"Level": [...], "Iteration": [...], "L": [...], "MeanA": [...], "MeanB": [...]}, null where a
  // value is undefined (l before the first update, a and b for demons). A level of more than
  // `perLevel` iterations keeps `perLevel` of them evenly spread, its first and last included;
  // "Iteration" says which.
  Json::Value ConvergenceJson(const std::vector<IterationRecord>& log, size_t perLevel = kConvergencePointsPerLevel);

  // {"Rigid": {"NMI", "EdgeRMSE"}, "Deformed": {...}}: the CT after the rigid stage and the
  // deformed CT against the CBCT (null where undefined).
  Json::Value SimilarityJson(const CaseSimilarity& similarity);

  // {"rigid": 1.2, "deformable": 3.4, ...}: jsoncpp keeps object keys sorted, so readers order
  // them by AllStages() (RunContext.h).
  Json::Value StageSecondsJson(const StageSeconds& seconds);
}
