// disc-register on DICOM folders (--rtstruct, --dicom-out), run as a child process on the
// plugin's synthetic study: the three DICOM outputs the plugin would store, readable by the
// project's readers, and every stage of the job timed in run order in summary.json.
#include "DicomFiles.h"
#include "RegReader.h"
#include "RtStructReader.h"
#include "SeriesReader.h"
#include "SyntheticStudy.h"

#include <gtest/gtest.h>
#include <json/reader.h>
#include <json/value.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace disc
{
  namespace
  {
    int RunTool(const std::string& arguments, std::string& output)
    {
      FILE* pipe = popen((std::string(DISC_REGISTER_PATH) + " " + arguments + " 2>&1").c_str(), "r");
      std::array<char, 4096> buffer;
      for (size_t n; (n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
      {
        output.append(buffer.data(), n);
      }
      const int status = pclose(pipe);
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }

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
    std::string output;
    ASSERT_EQ(RunTool(Inputs() + " --dicom-out --out " + out.string() +
                        " --device cpu --levels 1 --max-iterations 4 --quiet",
                      output),
              0)
      << output;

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
    std::string output;
    EXPECT_EQ(RunTool("--ct " + (folder_ / "ct" / "ct0000.dcm").string() + " --cbct " + (folder_ / "cbct").string() +
                        " --dicom-out --out " + (folder_ / "a").string(),
                      output),
              1);
    EXPECT_NE(output.find("DICOM series folders"), std::string::npos) << output;

    fs::create_directories(folder_ / "b" / "dicom");
    output.clear();
    EXPECT_EQ(RunTool(Inputs() + " --dicom-out --out " + (folder_ / "b").string(), output), 2);
    EXPECT_NE(output.find("already holds dicom/"), std::string::npos) << output;
  }
}
