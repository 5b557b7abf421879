#include "FieldOnlyRun.h"

namespace disc
{
  std::string MethodName(Mode mode)
  {
    return mode == Mode::Disc ? "DISC" : "demons";
  }

  CaseResult RegisterFieldOnly(const ReportOptions& options, Mode mode, const Image& ct, const Image& cbct,
                               double cbctPadding)
  {
    CaseInput input;
    input.ct = &ct;
    input.cbct = &cbct;
    input.params = options.params;
    input.params.mode = mode;
    input.params.cbctPaddingValue = cbctPadding;
    input.outputs = {true, false, false, false};
    return RegisterCase(input, RunContext());
  }
}
