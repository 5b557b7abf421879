#pragma once
// One case of the report: simulate, register with DISC and with plain demons through the CT-CBCT
// pipeline, score both against the truth, and draw the pictures.
#include "ArtefactFreeRun.h"
#include "CaseDiagnostics.h"
#include "Evaluation.h"
#include "IdentityRun.h"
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
    std::string name;     // "seed-<seed>", or the case folder's name; also the pictures' folder
    std::string source;   // what the case is (simulated phantom, or the folder it was read from)
    uint64_t seed = 0;
    double simulateSeconds = 0;
    int slice = 0;        // transverse slice of the pictures (the one with most tumour)
    std::vector<MethodRun> runs;
    CaseEvaluation evaluation;
    std::vector<Figure> figures;
    std::vector<std::string> peerFailures;  // "<peer>: <why>"
    CaseDiagnostics diagnostics;            // where the error lives, why DISC's mask rejects
    std::vector<IdentityOutcome> identity;  // --identity: the CBCT to its own primary
    std::vector<ArtefactFreeOutcome> artefactFree;  // --artefact-free: the CT to the primary
  };

  // Simulates the seed's case and scores it; writes the pictures under <reportFolder>/seed-<seed>/.
  CaseOutcome RunCase(const ReportOptions& options, uint64_t seed, const std::string& reportFolder, const LogSink& log);

  // Scores a given case (e.g. read from a disc-simulate folder); pictures under <reportFolder>/<name>/.
  CaseOutcome RunCase(const ReportOptions& options, const SyntheticCase& c, const std::string& name,
                      const std::string& reportFolder, const LogSink& log);
}
