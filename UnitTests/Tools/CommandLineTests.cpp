// disc-register (RunTool.h) on small files: the outputs of a round trip, and the
// one-line errors with their exit codes.
#include "ItkImageIo.h"
#include "Phantom.h"
#include "RunTool.h"

#include <gtest/gtest.h>
#include <json/reader.h>
#include <json/value.h>

#include <filesystem>

#include <unistd.h>
#include <fstream>

namespace fs = std::filesystem;

namespace disc
{
  namespace
  {
    const Mat3 kIdentity{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};

    size_t LineCount(const std::string& text)
    {
      return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
    }

    class DiscRegisterTool : public ::testing::Test
    {
    protected:
      static void SetUpTestSuite()
      {
        // One folder per process: ctest runs each test in its own process, side by side.
        folder_ = fs::temp_directory_path() / ("disc-itk-tests-cli-" + std::to_string(::getpid()));
        fs::remove_all(folder_);
        fs::create_directories(folder_);
        RigidTransform pose = Rotation({{0, 0, 1}}, 2);
        pose.translation = {{0, 4, 6}};
        WriteImage(SamplePhantom(CubeGrid(40, 3.0, {{-58.5, -58.5, -58.5}}, kIdentity), {{0, 0, 0}}, RigidTransform()),
                   (folder_ / "cbct.mha").string());
        WriteImage(SamplePhantom(CubeGrid(44, 3.0, {{-64.5, -60.5, -58.5}}, kIdentity), {{0, 0, 0}}, pose),
                   (folder_ / "ct.nii.gz").string());
      }

      static std::string Inputs()
      {
        return "--ct " + (folder_ / "ct.nii.gz").string() + " --cbct " + (folder_ / "cbct.mha").string();
      }

      static void TearDownTestSuite()
      {
        fs::remove_all(folder_);
      }

      static fs::path folder_;
    };

    fs::path DiscRegisterTool::folder_;
  }

  TEST_F(DiscRegisterTool, WritesAllOutputsAndSummary)
  {
    const fs::path out = folder_ / "out";
    const ToolOutcome outcome = RunDiscRegister(Inputs() + " --out " + out.string() +
                                    " --device cpu --levels 1 --max-iterations 4 --rigid-levels 2"
                                    " --rigid-iterations 100 --write-ab --quiet");
    ASSERT_EQ(outcome.exitCode, 0) << outcome.output;
    EXPECT_EQ(outcome.output, "");

    const Image cbct = ReadImage((folder_ / "cbct.mha").string());
    const DisplacementField field = ReadField((out / "field.mha").string());
    EXPECT_TRUE(field.geometry.SameGridAs(cbct.geometry));
    for (const char* name : {"deformed-ct.mha", "corrected-cbct.mha", "a.mha", "b.mha"})
    {
      EXPECT_TRUE(ReadImage((out / name).string()).geometry.SameGridAs(cbct.geometry)) << name;
    }
    EXPECT_TRUE(ReadMask((out / "valid-mask.mha").string()).geometry.SameGridAs(cbct.geometry));

    Json::Value summary;
    std::ifstream file(out / "summary.json");
    ASSERT_TRUE(Json::parseFromStream(Json::CharReaderBuilder(), file, &summary, nullptr));
    EXPECT_EQ(summary["parameters"]["MaxIterationsPerLevel"].asInt(), 4);
    EXPECT_EQ(summary["parameters"]["Device"].asString(), "cpu");
    EXPECT_EQ(summary["deformable"]["backend"].asString(), "cpu");
    ASSERT_EQ(summary["rigid"]["matrix"].size(), 4u);
    EXPECT_NEAR(summary["rigid"]["translationMm"][2].asDouble(), 6.0, 1.5);
    int iterations = 0;
    for (const auto& n : summary["deformable"]["iterationsPerLevel"])
    {
      iterations += n.asInt();
    }
    EXPECT_GE(iterations, 1);
    EXPECT_EQ(summary["deformable"]["log"].size(), static_cast<unsigned>(iterations));
    EXPECT_TRUE(summary["seconds"].isMember("total"));

    // Nothing else (no staging folder) is left behind.
    size_t entries = 0;
    for (const auto& entry : fs::directory_iterator(out))
    {
      EXPECT_EQ(entry.path().filename().string().rfind(".disc-register", 0), std::string::npos);
      entries++;
    }
    EXPECT_EQ(entries, 7u);
  }

  TEST_F(DiscRegisterTool, MissingFileIsAOneLineError)
  {
    const fs::path out = folder_ / "missing-out";
    const std::string missing = (folder_ / "nothing.mha").string();
    const ToolOutcome outcome =
      RunDiscRegister("--ct " + missing + " --cbct " + (folder_ / "cbct.mha").string() + " --out " + out.string());
    EXPECT_EQ(outcome.exitCode, 1);
    EXPECT_EQ(LineCount(outcome.output), 1u) << outcome.output;
    EXPECT_NE(outcome.output.find(missing + ": no such file or folder"), std::string::npos) << outcome.output;
    EXPECT_FALSE(fs::exists(out));
  }

  TEST_F(DiscRegisterTool, FolderWithoutSeriesIsAOneLineError)
  {
    const fs::path empty = folder_ / "empty";
    fs::create_directories(empty);
    const ToolOutcome outcome = RunDiscRegister("--ct " + empty.string() + " --cbct " + (folder_ / "cbct.mha").string() +
                                    " --out " + (folder_ / "empty-out").string());
    EXPECT_EQ(outcome.exitCode, 1);
    EXPECT_EQ(outcome.output, "disc-register: " + empty.string() + ": folder holds no DICOM image series\n");
  }

  TEST_F(DiscRegisterTool, UnknownOptionIsAOneLineError)
  {
    const ToolOutcome outcome = RunDiscRegister(Inputs() + " --out x --levles 2");
    EXPECT_EQ(outcome.exitCode, 2);
    EXPECT_EQ(LineCount(outcome.output), 1u) << outcome.output;
    EXPECT_NE(outcome.output.find("unknown argument \"--levles\""), std::string::npos) << outcome.output;
  }

  TEST_F(DiscRegisterTool, BadValuesAreOneLineErrors)
  {
    const std::pair<const char*, const char*> cases[] = {
      {"--levels two", "--levels expects a number, not \"two\""},
      {"--levels 9", "Levels must be between 1 and 6"},
      {"--sigma 1.5x", "--sigma expects a number"},
      {"--mode fast", "Mode must be \"disc\" or \"demons\""},
      {"--fill-radius 3,3", "--fill-radius expects r or rx,ry,rz"},
      {"--device", "--device needs a value"},
    };
    for (const auto& [arguments, message] : cases)
    {
      const ToolOutcome outcome = RunDiscRegister(Inputs() + " --out x " + arguments);
      EXPECT_EQ(outcome.exitCode, 2) << arguments;
      EXPECT_EQ(LineCount(outcome.output), 1u) << outcome.output;
      EXPECT_NE(outcome.output.find(message), std::string::npos) << outcome.output;
    }
  }

  TEST_F(DiscRegisterTool, MissingRequiredArgument)
  {
    const ToolOutcome outcome = RunDiscRegister("--ct a.mha --out x");
    EXPECT_EQ(outcome.exitCode, 2);
    EXPECT_NE(outcome.output.find("--ct, --cbct and --out are required"), std::string::npos) << outcome.output;
  }
}
