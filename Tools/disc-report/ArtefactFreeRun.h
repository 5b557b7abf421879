#pragma once
// Where the error comes from: the CT registered to the case's artefact-free primary CBCT (same
// anatomy, same truth field). Its field error is the deformation model's own share; the rest of
// the error with the real CBCT is what the CBCT's artefacts cost.
#include "FieldMetrics.h"
#include "Log.h"
#include "ReportOptions.h"
#include "SyntheticCase.h"

#include <string>
#include <vector>

namespace disc
{
  struct ArtefactFreeOutcome
  {
    std::string method;  // "DISC" or "demons"
    double seconds = 0;
    ErrorStats error;    // |u - truth| over the body, mm, as the report scores the CBCT's run
  };

  std::vector<ArtefactFreeOutcome> RunArtefactFree(const ReportOptions& options, const SyntheticCase& c,
                                                   const std::string& tag, const LogSink& log);
}
