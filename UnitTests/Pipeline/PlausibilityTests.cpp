// Refusals of implausible inputs and results by RegisterCase (flat images, a CT covering little
// of the CBCT, a rigid result beyond its bound), and the rigid correction they are measured by.
#include "Exception.h"
#include "Phantom.h"
#include "RegisterCase.h"
#include "RigidPlausibility.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};

    // A phantom CBCT and the same phantom as CT, the CT moved by `shift` (mm) in its frame.
    struct Pair
    {
      Image ct;
      Image cbct;
    };

    Pair MakePair(const Vec3& shift = {{0, 0, 0}})
    {
      Pair p;
      p.cbct = SamplePhantom(CubeGrid(32, 3.0, {{-46.5, -46.5, -46.5}}, kIdentity), {{0, 0, 0}}, RigidTransform());
      RigidTransform pose;
      pose.translation = shift;
      p.ct = SamplePhantom(CubeGrid(36, 3.0, {{-52.5, -52.5, -52.5}}, kIdentity), {{0, 0, 0}}, pose);
      return p;
    }

    RegistrationParams FastParams()
    {
      RegistrationParams params;
      params.device = DeviceChoice::Cpu;
      params.levels = 1;
      params.maxIterationsPerLevel = 5;
      params.rigid.levels = 2;
      params.rigid.iterationsPerLevel = 30;
      return params;
    }

    // The message RegisterCase refuses the pair with ("" when it registers it).
    std::string Refusal(const Pair& p, const RegistrationParams& params)
    {
      CaseInput input;
      input.ct = &p.ct;
      input.cbct = &p.cbct;
      input.params = params;
      try
      {
        RegisterCase(input, RunContext());
      }
      catch (const Exception& e)
      {
        EXPECT_EQ(ErrorKind::BadInput, e.GetKind()) << e.what();
        return e.what();
      }
      return "";
    }

    Mask Everything(const Geometry& g)
    {
      return Mask(g, 1);
    }
  }

  TEST(Plausibility, FlatImagesAreNamedAsFlat)
  {
    Pair flatCbct = MakePair();
    std::fill(flatCbct.cbct.voxels.begin(), flatCbct.cbct.voxels.end(), -1000.0f);
    const std::string cbct = Refusal(flatCbct, FastParams());
    EXPECT_NE(std::string::npos, cbct.find("the CBCT is flat")) << cbct;
    EXPECT_EQ(std::string::npos, cbct.find("overlap")) << cbct;

    Pair flatCt = MakePair();
    std::fill(flatCt.ct.voxels.begin(), flatCt.ct.voxels.end(), 0.0f);
    EXPECT_NE(std::string::npos, Refusal(flatCt, FastParams()).find("the CT is flat"));
  }

  TEST(Plausibility, RigidResultBeyondTheBoundIsRefused)
  {
    const Pair p = MakePair({{4, -3, 2}});
    RegistrationParams params = FastParams();
    EXPECT_EQ("", Refusal(p, params));  // a 5.4 mm set-up error is plausible
    params.plausibility.maxRigidCorrectionMm = 1.0;
    const std::string refusal = Refusal(p, params);
    EXPECT_NE(std::string::npos, refusal.find("implausible rigid result")) << refusal;
    EXPECT_NE(std::string::npos, refusal.find("Plausibility.MaxRigidCorrection (1 mm)")) << refusal;
  }

  TEST(Plausibility, LittleOverlapIsRefusedAtTheConfiguredShare)
  {
    Pair p = MakePair();
    p.ct.geometry.origin[2] += 60;  // the CT covers the CBCT's top ~35%
    RegistrationParams params = FastParams();
    params.rigid.enabled = false;
    params.plausibility.minimumOverlap = 0.2;
    EXPECT_EQ("", Refusal(p, params));
    params.plausibility.minimumOverlap = 0.5;
    const std::string refusal = Refusal(p, params);
    EXPECT_NE(std::string::npos, refusal.find("hardly overlap")) << refusal;
    EXPECT_NE(std::string::npos, refusal.find("Plausibility.MinimumOverlap 50%")) << refusal;
  }

  TEST(RigidCorrection, IsMeasuredFromTheNearerGeometricStartAtTheFieldOfViewCentre)
  {
    const Pair p = MakePair();  // both grids centred on the origin, the field-of-view centre
    const Mask all = Everything(p.cbct.geometry);
    RigidResult rigid;
    rigid.initialization = "centroids";  // whatever the stage started from
    rigid.transform.translation = {{3, 4, 0}};
    EXPECT_NEAR(5.0, MeasureRigidCorrection(rigid, p.ct, p.cbct, all).distanceMm, 1e-9);

    // Frames 2 m apart: the CBCT's field of view on the CT's centre is the reference; only the
    // step beyond it counts.
    Image far = p.ct;
    far.geometry.origin[0] += 2000;
    rigid.transform.translation = {{2000 + 6, 0, 8}};
    const RigidCorrection fromCentres = MeasureRigidCorrection(rigid, far, p.cbct, all);
    EXPECT_EQ("centres", fromCentres.reference);
    EXPECT_NEAR(2000, fromCentres.startTranslation[0], 1e-6);
    EXPECT_NEAR(10.0, fromCentres.distanceMm, 1e-6);

    // In one frame, a result 300 mm away is 300 mm, whichever start found it.
    rigid.transform.translation = {{300, 0, 0}};
    const RigidCorrection shared = MeasureRigidCorrection(rigid, p.ct, p.cbct, all);
    EXPECT_EQ("identity", shared.reference);
    EXPECT_NEAR(300.0, shared.distanceMm, 1e-6);

    // A rotation about the field-of-view centre moves it by nothing.
    rigid.transform = Rotation({{0, 0, 1}}, 20);
    EXPECT_NEAR(0.0, MeasureRigidCorrection(rigid, p.ct, p.cbct, all).distanceMm, 1e-6);

    rigid.initialization = "disabled";
    rigid.transform.translation = {{500, 0, 0}};
    EXPECT_EQ(0.0, MeasureRigidCorrection(rigid, p.ct, p.cbct, all).distanceMm);
  }
}
