#include "IdentityRun.h"

#include "FieldOnlyRun.h"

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
      IdentityOutcome o;
      o.method = MethodName(mode);
      log(LogLevel::Info, tag + ": " + o.method + ", CBCT to its own primary");
      const CaseResult r = RegisterFieldOnly(options, mode, c.cbctPrimary, c.cbct, options.params.cbctPaddingValue);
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
