#pragma once
// One case of the report: simulate, register with DISC and with plain demons through the CT-CBCT
// pipeline, score both against the truth, and draw the pictures.
#include "Evaluation.h"
#include "Log.h"
#include "RegisterCase.h"
#include "ReportOptions.h"

#include <string>
#include <vector>

namespace disc
{
  struct MethodRun
  {
    std::string name;                     // "DISC" or "demons"
    double seconds = 0;                   // the whole pipeline (rigid, resampling, deformable)
    double deformableSeconds = 0;
    std::vector<int> iterationsPerLevel;
    std::string backend;
    RigidResult rigid;
  };

  // The timings, iterations, back end and rigid result of one pipeline run.
  MethodRun SummariseRun(const std::string& name, const CaseResult& result);

  struct Figure
  {
    std::string file;     // relative to the report folder
    std::string caption;
  };

  struct CaseOutcome
  {
    uint64_t seed = 0;
    double simulateSeconds = 0;
    int slice = 0;        // transverse slice of the pictures (the one with most tumour)
    std::vector<MethodRun> runs;
    CaseEvaluation evaluation;
    std::vector<Figure> figures;
  };

  // Writes the pictures under <reportFolder>/seed-<seed>/.
  CaseOutcome RunCase(const ReportOptions& options, uint64_t seed, const std::string& reportFolder, const LogSink& log);
}
