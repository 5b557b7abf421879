// Accuracy floor of the whole CT-CBCT pipeline (ITK rigid stage, then DISC on the CPU) on a small
// physics-simulated case with known truth. The bounds are the values disc-report measured on this
// case (TestBed/results/README.md, 2026-12-17) with a margin: a change that makes the
// field worse than that fails here before it reaches a paper-size report.
#include "FieldMetrics.h"
#include "RegisterCase.h"
#include "SyntheticCase.h"

#include <gtest/gtest.h>

using namespace disc;

namespace
{
  const SyntheticCase& SmallPhysicsCase()
  {
    static const SyntheticCase c = [] {
      CaseOptions o = SmallCaseOptions();
      o.model = CbctModel::Physics;
      o.seed = 1;
      return MakeSyntheticCase(o);
    }();
    return c;
  }

  // Measured on 2026-12-17 (disc-report --case on this case, engine defaults, CPU); the engine is
  // not bit-reproducible, hence the margins. The identity bound guards against a worse drift; the
  // goal of issue 14 (< 0.3 mm) is far below today's value.
  const double kMeasuredMeanMm = 4.34, kMeanBoundMm = 5.0;
  const double kMeasuredP95Mm = 8.03, kP95BoundMm = 9.5;
  const double kMeasuredIdentityMm = 4.94, kIdentityBoundMm = 5.7;

  // The field alone, DISC on the CPU, from `ct` to the case's CBCT.
  CaseResult RegisterOnCpu(const SyntheticCase& c, const Image& ct)
  {
    CaseInput input;
    input.ct = &ct;
    input.cbct = &c.cbct;
    input.params.device = DeviceChoice::Cpu;
    input.params.cbctPaddingValue = c.options.paddingValue;
    input.outputs = {true, false, false, false};
    return RegisterCase(input, RunContext());
  }
}

TEST(Accuracy, DiscFieldErrorOnASmallPhysicsCaseStaysBelowTheMeasuredBound)
{
  const SyntheticCase& c = SmallPhysicsCase();
  const Mask body = StructureMask(c.cbctLabels, Label_Body);
  const CaseResult r = RegisterOnCpu(c, c.ct);
  const ErrorStats error = FieldError(r.CompositeField(), c.truth, body);
  const ErrorStats unregistered = FieldError(DisplacementField(c.cbct.geometry), c.truth, body);
  EXPECT_LT(error.mean, kMeanBoundMm) << "measured " << kMeasuredMeanMm << " mm";
  EXPECT_LT(error.p95, kP95BoundMm) << "measured " << kMeasuredP95Mm << " mm";
  EXPECT_LT(error.mean, 0.6 * unregistered.mean);  // the rigid stage and DIR remove most of the offset
  EXPECT_GT(JacobianDeterminant(r.CompositeField(), body).min, 0);
}

TEST(Accuracy, ACbctRegisteredToItsOwnPrimaryBarelyMoves)
{
  const SyntheticCase& c = SmallPhysicsCase();
  const Mask body = StructureMask(c.cbctLabels, Label_Body);
  const CaseResult r = RegisterOnCpu(c, c.cbctPrimary);
  const ErrorStats motion = FieldError(r.CompositeField(), DisplacementField(c.cbct.geometry), body);
  EXPECT_LT(motion.mean, kIdentityBoundMm) << "measured " << kMeasuredIdentityMm << " mm";
}
