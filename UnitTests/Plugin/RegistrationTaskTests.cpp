// The plugin's DICOM-to-DICOM task on the tiny synthetic study of the integration test.
#include "RegistrationTask.h"

#include "DicomDataset.h"
#include "Exception.h"
#include "RegGrid.h"
#include "RegReader.h"
#include "RtStructReader.h"
#include "SeriesReader.h"
#include "SyntheticStudy.h"
#include "contours/ContourRasterizer.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    std::string SeriesNumberOf(const std::string& bytes)
    {
      return GetString(*ParseDicom(bytes, "output")->getDataset(), DCM_SeriesNumber);
    }

    std::vector<std::string> Bytes(const std::vector<DicomInstance>& instances)
    {
      std::vector<std::string> files;
      for (const DicomInstance& i : instances)
      {
        files.push_back(i.bytes);
      }
      return files;
    }

    class RegistrationTaskTest : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        study_ = MakeSyntheticStudy();
        input_.ctFiles = Bytes(study_.ct.instances);
        input_.cbctFiles = Bytes(study_.cbct.instances);
        input_.structureSetFile = study_.structureSet.bytes;
        RegistrationParams& p = input_.parameters;
        p.device = DeviceChoice::Cpu;
        p.maxIterationsPerLevel = 30;
        p.rigid.levels = 2;
        p.rigid.iterationsPerLevel = 60;
        p.rigid.samplingFraction = 0.5;
        input_.regGridSpacingMm = 4.0;
      }

      SyntheticStudy study_;
      RegistrationTaskInput input_;
    };
  }

  TEST_F(RegistrationTaskTest, ProducesTheThreeOutputsOnTheCbct)
  {
    std::vector<double> fractions;
    const RegistrationTaskOutput out = RunRegistrationTask(
      input_, [&](double f, const std::string&) { fractions.push_back(f); }, nullptr, nullptr);

    ASSERT_FALSE(fractions.empty());
    for (size_t n = 1; n < fractions.size(); n++)
    {
      EXPECT_LE(fractions[n - 1], fractions[n] + 1e-9);
    }
    EXPECT_DOUBLE_EQ(1.0, fractions.back());
    EXPECT_EQ("cpu", out.device);

    // Corrected CBCT: one instance per CBCT slice, a new series.
    EXPECT_EQ(study_.cbct.instances.size(), out.correctedCbct.size());
    EXPECT_FALSE(out.correctedSeriesUid.empty());
    EXPECT_NE(study_.cbct.info.seriesInstanceUid, out.correctedSeriesUid);

    // REG: CBCT frame registered, CT frame as source, the grid of the configured spacing.
    const DeformableRegistrationContents reg = ReadDeformableRegistration(out.registration.bytes);
    EXPECT_EQ(study_.cbct.info.frameOfReferenceUid, reg.registeredFrameOfReferenceUid);
    EXPECT_EQ(study_.ct.info.frameOfReferenceUid, reg.sourceFrameOfReferenceUid);
    const Geometry vectorGrid = CoarseVectorGrid(study_.cbctGrid, 4.0);
    EXPECT_EQ(vectorGrid.size, reg.grid.size);
    EXPECT_NE(study_.cbctGrid.size, reg.grid.size);
    EXPECT_EQ(3 * vectorGrid.VoxelCount(), reg.vectors.size());

    // Every output is numbered and described after the CBCT it comes from.
    EXPECT_EQ(std::to_string(91000 + study_.cbct.info.seriesNumber % 1000), SeriesNumberOf(out.registration.bytes));
    EXPECT_EQ(std::to_string(92000 + study_.cbct.info.seriesNumber % 1000), SeriesNumberOf(out.correctedCbct[0].bytes));
    EXPECT_EQ(std::to_string(93000 + study_.cbct.info.seriesNumber % 1000), SeriesNumberOf(out.structureSet->bytes));
    EXPECT_EQ("DISC corrected CBCT of " + study_.cbct.info.seriesDescription + " (series " +
                std::to_string(study_.cbct.info.seriesNumber) + ")",
              ReadCtSeries(Bytes(out.correctedCbct)).info.seriesDescription);

    // Propagated structures that lie inside the CBCT's field of view are whole.
    for (const Json::Value& m : out.metrics["Structures"])
    {
      EXPECT_GT(m["ShareOfVolumeInFieldOfView"].asDouble(), 0.995) << m["Name"].asString();
      EXPECT_EQ("PROPAGATED", m["Observation"].asString());
    }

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

    EXPECT_TRUE(out.metrics["Deformable"]["IterationsPerLevel"].isArray());
    EXPECT_EQ("Sphere", out.metrics["Structures"][0]["Name"].asString());
  }

  TEST_F(RegistrationTaskTest, WithoutStructureSetNoRtstructIsWritten)
  {
    input_.structureSetFile.reset();
    input_.parameters.levels = 1;
    input_.parameters.maxIterationsPerLevel = 5;
    const RegistrationTaskOutput out = RunRegistrationTask(input_, nullptr, nullptr, nullptr);
    EXPECT_FALSE(out.structureSet.has_value());
    EXPECT_EQ(study_.cbct.instances.size(), out.correctedCbct.size());
  }

  TEST_F(RegistrationTaskTest, UnusableSeriesFailsNamingIt)
  {
    input_.cbctFiles.erase(input_.cbctFiles.begin() + 5);  // a missing slice
    try
    {
      RunRegistrationTask(input_, nullptr, nullptr, nullptr);
      FAIL() << "a CBCT with a missing slice was accepted";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(ErrorKind::BadInput, e.GetKind());
      EXPECT_NE(std::string::npos, std::string(e.what()).find("CBCT series")) << e.what();
    }

    input_.cbctFiles = Bytes(study_.cbct.instances);
    input_.structureSetFile = std::string("not DICOM");
    EXPECT_THROW(RunRegistrationTask(input_, nullptr, nullptr, nullptr), Exception);
  }

  TEST_F(RegistrationTaskTest, CancelFlagStopsTheTask)
  {
    std::atomic<bool> cancel{true};
    try
    {
      RunRegistrationTask(input_, nullptr, &cancel, nullptr);
      FAIL() << "not cancelled";
    }
    catch (const Exception& e)
    {
      EXPECT_EQ(ErrorKind::Cancelled, e.GetKind());
    }
  }
}
