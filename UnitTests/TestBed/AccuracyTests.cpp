// Accuracy floor of the whole CT-CBCT pipeline (ITK rigid stage, then DISC on the CPU) on a small
// physics-simulated case with known truth. The bounds are the values disc-report measured on this
// case (TestBed/results/2026-12-18-stopping) with a margin: a change that makes the field worse
// than that fails here before it reaches a paper-size report.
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

  // Measured on 2026-12-22 with a in [0.1, 2] x median(a), FullLevelStopWindow 20, FillH 50 and
  // HU0Floor 100, which changes nothing measurable on this case (disc-report --size small
  // --seeds 1, engine defaults, CPU; TestBed/results/2026-12-22-fill-h;
  // 2.03 / 3.92 mm and 1.17 mm with FillH 100, 2.04 / 3.88 mm and 1.19 mm with the full level's
  // window 10); the engine is not bit-reproducible, hence the margins. With the published range
  // it measured 2.10 / 4.21 mm and moved 1.13 mm on the identity (2026-12-22-delivered), with the
  // published stopping rule alone 3.59 / 6.07 mm and 1.63 mm, and without FovMargin 4.16 / 7.86 mm
  // and 4.89 mm. The identity bound guards against the drift; the goal of issue 14 (< 0.3 mm) is
  // below today's value.
  const double kMeasuredMeanMm = 2.02, kMeanBoundMm = 2.5;
  const double kMeasuredP95Mm = 3.88, kP95BoundMm = 4.8;
  const double kMeasuredIdentityMm = 1.13, kIdentityBoundMm = 1.7;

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
