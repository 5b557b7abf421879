// A case from DICOM files to DICOM files, as the plugin's job runs it (ReadDicomCase ->
// RegisterCase -> WriteDicomCase), on the tiny synthetic study of the integration test.
#include "CaseMetricsJson.h"
#include "CaseReading.h"
#include "CaseWriting.h"
#include "Exception.h"
#include "RegReader.h"
#include "RtStructReader.h"
#include "SyntheticStudy.h"
#include "contours/ContourRasterizer.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    std::vector<std::string> Bytes(const std::vector<DicomInstance>& instances)
    {
      std::vector<std::string> files;
      for (const DicomInstance& i : instances)
      {
        files.push_back(i.bytes);
      }
      return files;
    }

    struct Outcome
    {
      CaseResult result;
      DicomOutputs outputs;
      Json::Value metrics;
    };

    class DicomCaseTest : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        study_ = MakeSyntheticStudy();
        ctFiles_ = Bytes(study_.ct.instances);
        cbctFiles_ = Bytes(study_.cbct.instances);
        structureSetFile_ = study_.structureSet.bytes;
        params_.device = DeviceChoice::Cpu;
        params_.maxIterationsPerLevel = 30;
        params_.rigid.levels = 2;
        params_.rigid.iterationsPerLevel = 60;
        params_.rigid.samplingFraction = 0.5;
      }

      Outcome Run(const RunContext& context = RunContext())
      {
        const DicomCase input = ReadDicomCase(ctFiles_, cbctFiles_, structureSetFile_);
        CaseInput registration;
        registration.ct = &input.ct.image;
        registration.cbct = &input.cbct.image;
        registration.ctStructures = input.structureSet ? &input.structureSet->structures : nullptr;
        registration.params = params_;
        Outcome out;
        out.result = RegisterCase(registration, context);
        out.outputs = WriteDicomCase(input, out.result, params_.mode, OutputDescriptions(), "test");
        out.metrics = CaseMetricsJson(out.result, registration.ctStructures);
        return out;
      }

      SyntheticStudy study_;
      std::vector<std::string> ctFiles_;
      std::vector<std::string> cbctFiles_;
      std::optional<std::string> structureSetFile_;
      RegistrationParams params_;
    };
  }

  TEST_F(DicomCaseTest, ProducesTheThreeOutputsOnTheCbct)
  {
    const ProgressPlan plan({Stage::Rigid, Stage::Resample, Stage::Deformable, Stage::Propagation});
    std::vector<double> fractions;
    const Outcome outcome = Run(RunContext(nullptr, [&](const Progress& p) { fractions.push_back(plan.Overall(p)); },
                                           nullptr));
    const DicomOutputs& out = outcome.outputs;

    ASSERT_FALSE(fractions.empty());
    for (size_t n = 1; n < fractions.size(); n++)
    {
      EXPECT_LE(fractions[n - 1], fractions[n] + 1e-9);
    }
    EXPECT_DOUBLE_EQ(1.0, fractions.back());
    EXPECT_EQ("cpu", outcome.result.registration.backend);

    // Corrected CBCT: one instance per CBCT slice, a new series.
    EXPECT_EQ(study_.cbct.instances.size(), out.correctedCbct.size());
    EXPECT_FALSE(out.correctedSeriesUid.empty());
    EXPECT_NE(study_.cbct.info.seriesInstanceUid, out.correctedSeriesUid);

    // REG: CBCT frame registered, CT frame as source, the grid is the CBCT's.
    const DeformableRegistrationContents reg = ReadDeformableRegistration(out.registration.bytes);
    EXPECT_EQ(study_.cbct.info.frameOfReferenceUid, reg.registeredFrameOfReferenceUid);
    EXPECT_EQ(study_.ct.info.frameOfReferenceUid, reg.sourceFrameOfReferenceUid);
    EXPECT_EQ(study_.cbctGrid.size, reg.grid.size);
    EXPECT_EQ(3 * study_.cbctGrid.VoxelCount(), reg.vectors.size());

    // RTSTRUCT: each ROI keeps its identity and overlaps the moved structure on the CBCT.
    const StructureSet rt = ReadRtStruct(out.structureSet->bytes);
    EXPECT_EQ(study_.cbct.info.seriesInstanceUid, rt.referencedSeriesInstanceUid);
    ASSERT_EQ(study_.structures.size(), rt.structures.size());
    for (size_t n = 0; n < rt.structures.size(); n++)
    {
      const Structure& s = rt.structures[n];
      EXPECT_EQ(study_.structures[n].name, s.name);
      EXPECT_EQ(study_.structures[n].number, s.number);
      EXPECT_EQ(study_.structures[n].color, s.color);
      const Mask propagated = RasterizeContours(s.contours, study_.cbctGrid);
      const Mask truth = SyntheticStructureMask(s.name, study_.cbctGrid, study_.options.shiftMm);
      const Mask unmoved = SyntheticStructureMask(s.name, study_.cbctGrid, {{0, 0, 0}});
      EXPECT_GT(Dice(propagated, truth), 0.8) << s.name;
      EXPECT_GT(Dice(propagated, truth), Dice(unmoved, truth)) << s.name;  // the shift was found
    }

    EXPECT_TRUE(outcome.metrics["Deformable"]["IterationsPerLevel"].isArray());
    EXPECT_EQ("Sphere", outcome.metrics["Structures"][0]["Name"].asString());
  }

  TEST_F(DicomCaseTest, WithoutStructureSetNoRtstructIsWritten)
  {
    structureSetFile_.reset();
    params_.levels = 1;
    params_.maxIterationsPerLevel = 5;
    const Outcome outcome = Run();
    EXPECT_FALSE(outcome.outputs.structureSet.has_value());
    EXPECT_EQ(study_.cbct.instances.size(), outcome.outputs.correctedCbct.size());
    EXPECT_EQ(0u, outcome.metrics["Structures"].size());
  }

  TEST_F(DicomCaseTest, UnusableSeriesFailsNamingIt)
  {
    cbctFiles_.erase(cbctFiles_.begin() + 5);  // a missing slice
    try
    {
      Run();
      FAIL() << "a CBCT with a missing slice was accepted";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(ErrorKind::BadInput, e.GetKind());
      EXPECT_NE(std::string::npos, std::string(e.what()).find("CBCT series")) << e.what();
    }

    cbctFiles_ = Bytes(study_.cbct.instances);
    structureSetFile_ = std::string("not DICOM");
    EXPECT_THROW(Run(), Exception);
  }

  TEST_F(DicomCaseTest, CancelFlagStopsTheCase)
  {
    std::atomic<bool> cancel{true};
    try
    {
      Run(RunContext(nullptr, nullptr, &cancel));
      FAIL() << "not cancelled";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(ErrorKind::Cancelled, e.GetKind());
    }
  }
}
