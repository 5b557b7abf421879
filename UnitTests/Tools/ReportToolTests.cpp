// disc-report (RunTool.h) on a small simulated case whose CT keeps a scanner frame 335 mm from the
// CBCT's, as the real-CT anatomies of the accuracy report do: elastix, the peer every accuracy
// claim is judged against, must register it from its own start, and the artefact-free run must
// score both engine methods against the truth.
#include "ItkImageIo.h"
#include "RunTool.h"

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
    Json::Value ReadJson(const fs::path& file)
    {
      std::ifstream in(file);
      Json::Value value;
      Json::CharReaderBuilder builder;
      std::string errors;
      EXPECT_TRUE(Json::parseFromStream(builder, in, &value, &errors)) << file << ": " << errors;
      return value;
    }

    const Json::Value* Result(const Json::Value& c, const std::string& method)
    {
      for (const auto& r : c["results"])
      {
        if (r["method"].asString() == method)
        {
          return &r;
        }
      }
      return nullptr;
    }

    TEST(DiscReportTool, ElastixRegistersFramesFarApartAndTheArtefactFreeRunIsScored)
    {
      if (RunTool("command -v", "elastix").exitCode != 0)
      {
        GTEST_SKIP() << "elastix is not installed (Resources/Scripts/install-deps.sh installs it)";
      }
      const fs::path folder = fs::temp_directory_path() / ("disc-tools-report-" + std::to_string(::getpid()));
      fs::remove_all(folder);
      fs::create_directories(folder);
      // A phantom CT moved into a scanner frame far from the CBCT's, then the anatomy of a case.
      const ToolOutcome phantom =
        RunTool(DISC_SIMULATE_PATH, "--out " + (folder / "phantom").string() +
                                      " --size small --seed 1 --no-dicom --quiet --threads 2");
      ASSERT_EQ(phantom.exitCode, 0) << phantom.output;
      Image anatomy = ReadImage((folder / "phantom" / "ct.mha").string());
      anatomy.geometry.origin[1] += 150;
      anatomy.geometry.origin[2] += 300;
      WriteImage(anatomy, (folder / "anatomy.mha").string());
      const ToolOutcome simulated =
        RunTool(DISC_SIMULATE_PATH, "--out " + (folder / "case").string() + " --ct " + (folder / "anatomy.mha").string() +
                                      " --size small --seed 3 --no-dicom --quiet --threads 2");
      ASSERT_EQ(simulated.exitCode, 0) << simulated.output;
      const ToolOutcome report =
        RunTool(DISC_REPORT_PATH, "--out " + (folder / "report").string() + " --case " + (folder / "case").string() +
                                    " --peers elastix --artefact-free on --device cpu --threads 2");
      ASSERT_EQ(report.exitCode, 0) << report.output;
      const Json::Value json = ReadJson(folder / "report" / "report.json");
      ASSERT_EQ(json["cases"].size(), 1u);
      const Json::Value& c = json["cases"][0];
      // From the identity start elastix found no CT sample under the CBCT and failed here.
      EXPECT_TRUE(c["peerFailures"].empty()) << c["peerFailures"].toStyledString();
      const Json::Value* elastix = Result(c, "elastix");
      const Json::Value* demons = Result(c, "demons");
      ASSERT_TRUE(elastix && demons);
      EXPECT_LT((*elastix)["fieldErrorBody"]["meanMm"].asDouble(), 10.0);  // 2.2 mm measured

      const Json::Value& artefactFree = c["diagnostics"]["artefactFree"];
      ASSERT_EQ(artefactFree.size(), 2u);
      EXPECT_EQ(artefactFree[0]["method"].asString(), "DISC");
      EXPECT_EQ(artefactFree[1]["method"].asString(), "demons");
      for (const auto& a : artefactFree)
      {
        const double mean = a["fieldErrorBody"]["mean"].asDouble();
        EXPECT_TRUE(mean > 0 && mean < 10.0) << a["method"].asString() << ": " << mean;
      }
      // Plain demons is led by the CBCT's artefacts: without them its error falls (3.4 to 1.5 mm
      // measured), so the run did register the primary, not the CBCT again.
      EXPECT_LT(artefactFree[1]["fieldErrorBody"]["mean"].asDouble(),
                0.8 * (*demons)["fieldErrorBody"]["meanMm"].asDouble());
      fs::remove_all(folder);
    }
  }
}
