#pragma once
// One pipeline run of a report diagnostic (IdentityRun, ArtefactFreeRun): the report's
// parameters in `mode`, the field the only output, the engine's log left out.
#include "RegisterCase.h"
#include "ReportOptions.h"

#include <string>

namespace disc
{
  // "DISC" or "demons", as the report names the two modes.
  std::string MethodName(Mode mode);

  // `cbctPadding` replaces the parameters' CbctPaddingValue.
  CaseResult RegisterFieldOnly(const ReportOptions& options, Mode mode, const Image& ct, const Image& cbct,
                               double cbctPadding);
}
