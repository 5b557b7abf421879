#include "IdentityRun.h"

#include "RegisterCase.h"

#include <cmath>

namespace disc
{
  std::vector<IdentityOutcome> RunIdentity(const ReportOptions& options, const SyntheticCase& c, const std::string& tag,
                                           const LogSink& log)
  {
    std::vector<IdentityOutcome> outcomes;
    const Mask body = StructureMask(c.cbctLabels, Label_Body);
    const DisplacementField zero(c.cbct.geometry);
    for (Mode mode : {Mode::Disc, Mode::Demons})
    {
      RegistrationParams params = options.params;
      params.mode = mode;
      IdentityOutcome o;
      o.method = mode == Mode::Disc ? "DISC" : "demons";
      log(LogLevel::Info, tag + ": " + o.method + ", CBCT to its own primary");
      CaseInput input;
      input.ct = &c.cbctPrimary;
      input.cbct = &c.cbct;
      input.params = params;
      input.outputs = {true, false, false, false};
      const CaseResult r = RegisterCase(input, RunContext());
      o.seconds = r.totalSeconds;
      o.motion = FieldError(r.CompositeField(), zero, body);
      o.deformable = FieldError(r.registration.field, zero, body);
      o.rigidDegrees = r.rigid.transform.RotationAngleDegrees();
      const auto& t = r.rigid.transform.translation;
      o.rigidMm = std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
      outcomes.push_back(o);
    }
    return outcomes;
  }
}
