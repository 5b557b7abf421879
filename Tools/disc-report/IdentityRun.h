#pragma once
// The truth-zero check: a CBCT registered to its own artefact-free primary (same grid, same
// anatomy) should not move; how far each method's field moves inside the body is its error.
#include "FieldMetrics.h"
#include "Log.h"
#include "ReportOptions.h"
#include "SyntheticCase.h"

#include <string>
#include <vector>

namespace disc
{
  struct IdentityOutcome
  {
    std::string method;    // "DISC" or "demons"
    double seconds = 0;
    ErrorStats motion;     // |v(x)| of the composite field over the body, mm
    ErrorStats deformable; // |u(x)| of the engine's field alone (after the rigid stage)
    double rigidDegrees = 0, rigidMm = 0;  // the rigid stage's rotation and translation
  };

  std::vector<IdentityOutcome> RunIdentity(const ReportOptions& options, const SyntheticCase& c, const std::string& tag,
                                           const LogSink& log);
}
