// disc-register on DICOM folders (--rtstruct, --dicom-out), run as a child process on the
// plugin's synthetic study: the three DICOM outputs the plugin would store, readable by the
// project's readers, and every stage of the job timed in run order in summary.json.
#include "DicomFiles.h"
#include "RegReader.h"
#include "RtStructReader.h"
#include "RunTool.h"
#include "SeriesReader.h"
#include "SyntheticStudy.h"

#include <gtest/gtest.h>
#include <json/reader.h>
#include <json/value.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace disc
{
  namespace
  {
    class DiscRegisterDicom : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        folder_ = fs::temp_directory_path() / ("disc-tools-dicom-" + std::to_string(::getpid()));
        fs::remove_all(folder_);
        study_ = MakeSyntheticStudy();
        WriteInstances(study_.ct.instances, (folder_ / "ct").string(), "ct");
        WriteInstances(study_.cbct.instances, (folder_ / "cbct").string(), "cbct");
        WriteInstances({study_.structureSet}, (folder_ / "rtstruct").string(), "rs");
      }

      void TearDown() override
      {
        fs::remove_all(folder_);
      }

      std::string Inputs() const
      {
        return "--ct " + (folder_ / "ct").string() + " --cbct " + (folder_ / "cbct").string() + " --rtstruct " +
               (folder_ / "rtstruct" / "rs0000.dcm").string();
      }

      fs::path folder_;
      SyntheticStudy study_;
    };
  }

  TEST_F(DiscRegisterDicom, WritesThePluginsOutputsAndTimesEveryStage)
  {
    const fs::path out = folder_ / "out";
    const ToolOutcome run =
      RunDiscRegister(Inputs() + " --dicom-out --out " + out.string() + " --device cpu --levels 1 --max-iterations 4 --quiet");
    ASSERT_EQ(run.exitCode, 0) << run.output;

    const auto reg = ReadDeformableRegistration(ReadFileBytes((out / "dicom/registration/REG0000.dcm").string()));
    EXPECT_EQ(reg.study.patientId, study_.options.patientId);
    EXPECT_EQ(ListDicomFiles((out / "dicom/corrected-cbct").string()).size(), study_.cbct.instances.size());
    EXPECT_TRUE(ReadCtSeriesDirectory((out / "dicom/corrected-cbct").string()).image.geometry.SameGridAs(study_.cbctGrid));
    const StructureSet propagated = ReadRtStruct(ReadFileBytes((out / "dicom/structures/RS0000.dcm").string()));
    EXPECT_EQ(propagated.structures.size(), study_.structures.size());

    Json::Value summary;
    std::ifstream file(out / "summary.json");
    ASSERT_TRUE(Json::parseFromStream(Json::CharReaderBuilder(), file, &summary, nullptr));
    std::vector<std::string> stages;
    for (const auto& stage : summary["stages"])
    {
      stages.push_back(stage["stage"].asString());
      EXPECT_GE(stage["seconds"].asDouble(), 0) << stages.back();
    }
    const std::vector<std::string> expected = {"read",   "decode", "rigid",       "resample", "deformable",
                                               "propagation", "write", "encode", "write dicom", "total"};
    EXPECT_EQ(stages, expected);
    EXPECT_EQ(summary["deformable"]["secondsPerLevel"].size(), 1u);
  }

  TEST_F(DiscRegisterDicom, RefusesImageFilesAndAnEarlierRunsDicomFolder)
  {
    const ToolOutcome imageFile = RunDiscRegister("--ct " + (folder_ / "ct" / "ct0000.dcm").string() + " --cbct " +
                                                  (folder_ / "cbct").string() + " --dicom-out --out " +
                                                  (folder_ / "a").string());
    EXPECT_EQ(imageFile.exitCode, 1);
    EXPECT_NE(imageFile.output.find("DICOM series folders"), std::string::npos) << imageFile.output;

    fs::create_directories(folder_ / "b" / "dicom");
    const ToolOutcome earlier = RunDiscRegister(Inputs() + " --dicom-out --out " + (folder_ / "b").string());
    EXPECT_EQ(earlier.exitCode, 2);
    EXPECT_NE(earlier.output.find("already holds dicom/"), std::string::npos) << earlier.output;
  }
}
