#include "Configuration.h"
#include "Exception.h"
#include "JsonText.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    std::string WriteParameters(const RegistrationParams& params)
    {
      return ParametersToJson(params).toStyledString();
    }

    // The message of the Exception that parsing `section` throws ("" when none).
    std::string ErrorOf(const std::string& section)
    {
      try
      {
        ParseConfiguration(JsonText(section));
      }
      catch (const Exception& e)
      {
        return e.what();
      }
      return "";
    }
  }

  TEST(Configuration, EmptySectionGivesTheDefaults)
  {
    const Configuration config = ParseConfiguration(JsonText("{}"));
    const RegistrationParams defaults;
    EXPECT_TRUE(config.enabled);
    EXPECT_TRUE(config.automaticProcessing);
    EXPECT_EQ(1, config.concurrentJobs);
    EXPECT_EQ(defaults.levels, config.parameters.levels);
    EXPECT_EQ(defaults.maxIterationsPerLevel, config.parameters.maxIterationsPerLevel);
    EXPECT_EQ(DeviceChoice::Auto, config.parameters.device);
    EXPECT_FALSE(config.cbct.seriesDescription.source.empty());
    EXPECT_EQ("DISC corrected CBCT", config.outputs.correctedCbct);
    EXPECT_DOUBLE_EQ(kDefaultVectorGridSpacingMm, config.regGridSpacingMm);
    EXPECT_TRUE(config.forwardTo.empty());
  }

  TEST(Configuration, EveryKeyIsRead)
  {
    const Configuration config = ParseConfiguration(JsonText(R"({
      "Enable": true, "AutomaticProcessing": false, "ConcurrentJobs": 3, "JobPriority": 5, "Device": "cpu",
      "SynchronousTimeout": 7,
      "CbctRules": {"SeriesDescription": "^daily", "Manufacturer": "", "StationName": "LINAC1", "ImageType": "CONE"},
      "PlanningCtRules": {"SeriesDescription": "plan", "PreferStructureSetReference": false},
      "OutputSeriesDescriptions": {"Registration": "REG", "CorrectedCBCT": "CBCTc", "RTSTRUCT": "RS"},
      "RegGridSpacing": 4.5, "ForwardTo": "PACS",
      "Parameters": {"Mode": "demons", "Force": "passive", "Levels": 3, "MaxIterationsPerLevel": 20,
                     "StopEpsilon": 0.001, "StopWindow": 5, "SmoothingSigma": 2.0, "GlobalShift": false,
                     "IntensityDifferenceThreshold": 3.5, "PatchRadius": [2, 2, 1], "FillRadius": 2, "FillH": 80, "HU0": 120, "HU0Floor": 10,
                     "AMin": 0.4, "AMax": 1.8, "AMinFactor": 0.4, "AMaxFactor": 1.6, "CbctPaddingValue": -1000,
                     "Rigid": {"Enabled": false, "Levels": 2, "IterationsPerLevel": 50, "SamplingFraction": 0.1,
                               "HistogramBins": 32},
                     "Plausibility": {"MaxRigidCorrection": 50, "MinimumOverlap": 0.25}}
    })"));
    EXPECT_EQ(7, config.synchronousTimeoutSeconds);
    EXPECT_DOUBLE_EQ(50, config.parameters.plausibility.maxRigidCorrectionMm);
    EXPECT_DOUBLE_EQ(0.25, config.parameters.plausibility.minimumOverlap);
    EXPECT_FALSE(config.automaticProcessing);
    EXPECT_EQ(3, config.concurrentJobs);
    EXPECT_EQ(5, config.jobPriority);
    EXPECT_EQ(DeviceChoice::Cpu, config.parameters.device);
    EXPECT_TRUE(config.cbct.seriesDescription.Matches("Daily CBCT"));
    EXPECT_FALSE(config.cbct.seriesDescription.Matches("CBCT daily"));
    EXPECT_FALSE(config.cbct.manufacturer.Matches("Varian"));  // empty rule: off
    EXPECT_TRUE(config.cbct.stationName.Matches("linac1"));
    EXPECT_EQ("plan", config.planningCt.seriesDescription.source);
    EXPECT_FALSE(config.planningCt.preferStructureSetReference);
    EXPECT_EQ("CBCTc", config.outputs.correctedCbct);
    EXPECT_DOUBLE_EQ(4.5, config.regGridSpacingMm);
    EXPECT_EQ("PACS", config.forwardTo);
    const RegistrationParams& p = config.parameters;
    EXPECT_EQ(Mode::Demons, p.mode);
    EXPECT_EQ(ForceType::Passive, p.force);
    EXPECT_EQ(3, p.levels);
    EXPECT_EQ(20, p.maxIterationsPerLevel);
    EXPECT_DOUBLE_EQ(0.001, p.stopEpsilon);
    EXPECT_EQ(5, p.stopWindow);
    EXPECT_FALSE(p.globalShift);
    EXPECT_DOUBLE_EQ(3.5, p.intensityDifferenceThreshold);
    EXPECT_EQ((std::array<int, 3>{{2, 2, 1}}), p.patchRadius);
    EXPECT_EQ((std::array<int, 3>{{2, 2, 2}}), p.fillRadius);
    EXPECT_DOUBLE_EQ(120, p.hu0);
    EXPECT_DOUBLE_EQ(1.8, p.aMax);
    EXPECT_DOUBLE_EQ(-1000, p.cbctPaddingValue);
    EXPECT_FALSE(p.rigid.enabled);
    EXPECT_EQ(32, p.rigid.histogramBins);
  }

  TEST(Configuration, UnknownKeysAreNamed)
  {
    EXPECT_EQ("DISC.AutomaticProcesing: unknown key", ErrorOf(R"({"AutomaticProcesing": true})"));
    EXPECT_EQ("DISC.Parameters.Levls: unknown key", ErrorOf(R"({"Parameters": {"Levls": 2}})"));
    EXPECT_EQ("DISC.Parameters.Rigid.Enable: unknown key", ErrorOf(R"({"Parameters": {"Rigid": {"Enable": false}}})"));
    EXPECT_EQ("DISC.CbctRules.Modality: unknown key", ErrorOf(R"({"CbctRules": {"Modality": "CT"}})"));
  }

  TEST(Configuration, WrongTypesAndRangesAreNamed)
  {
    EXPECT_NE(std::string::npos, ErrorOf(R"({"AutomaticProcessing": "yes"})").find("DISC.AutomaticProcessing"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"ConcurrentJobs": 0})").find("DISC.ConcurrentJobs"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": {"Levels": 9}})").find("DISC.Parameters.Levels"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": {"FillH": "100"}})").find("DISC.Parameters.FillH"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": {"PatchRadius": [1, 1]}})").find("DISC.Parameters.PatchRadius"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": "fast"})").find("DISC.Parameters must be a JSON object"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Device": "gpu"})").find("DISC.Device"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": {"Mode": "fast"}})").find("DISC.Parameters"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"OutputSeriesDescriptions": {"RTSTRUCT": ""}})").find("OutputSeriesDescriptions"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"RegGridSpacing": -1})").find("DISC.RegGridSpacing"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"RegGridSpacing": "3"})").find("DISC.RegGridSpacing"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"ForwardTo": 1})").find("DISC.ForwardTo"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"SynchronousTimeout": 0})").find("DISC.SynchronousTimeout"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"SynchronousTimeout": 1e6})").find("DISC.SynchronousTimeout"));
  }

  TEST(Configuration, EngineValidationIsReportedWithTheKey)
  {
    // In range for the reader, rejected by RegistrationParams::Validate.
    const std::string error = ErrorOf(R"({"Parameters": {"SmoothingSigma": 50}})");
    EXPECT_NE(std::string::npos, error.find("DISC.Parameters"));
    EXPECT_NE(std::string::npos, error.find("SmoothingSigma"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Parameters": {"AMin": 2, "AMax": 1}})").find("AMin"));
  }

  TEST(Configuration, BadRegularExpressionIsNamed)
  {
    const std::string error = ErrorOf(R"({"CbctRules": {"StationName": "OBI("}})");
    EXPECT_NE(std::string::npos, error.find("DISC.CbctRules.StationName"));
    EXPECT_NE(std::string::npos, error.find("OBI("));
  }
}

#include <fstream>
#include <sstream>

namespace disc
{
  TEST(Configuration, SampleOrthancJsonHoldsTheDefaults)
  {
    std::ifstream file(DISC_SOURCE_DIR "/orthanc.json");
    ASSERT_TRUE(file.good());
    std::stringstream text;
    text << file.rdbuf();
    const Json::Value orthanc = JsonText(text.str());  // comments are allowed, as in Orthanc
    ASSERT_TRUE(orthanc.isMember("DISC"));

    const Configuration sample = ParseConfiguration(orthanc["DISC"]);
    const Configuration defaults = DefaultConfiguration();
    EXPECT_EQ(defaults.cbct.seriesDescription.source, sample.cbct.seriesDescription.source);
    EXPECT_EQ(defaults.cbct.manufacturer.source, sample.cbct.manufacturer.source);
    EXPECT_EQ(defaults.cbct.stationName.source, sample.cbct.stationName.source);
    EXPECT_EQ(defaults.cbct.imageType.source, sample.cbct.imageType.source);
    EXPECT_EQ(defaults.outputs.registration, sample.outputs.registration);
    EXPECT_DOUBLE_EQ(defaults.regGridSpacingMm, sample.regGridSpacingMm);
    EXPECT_EQ(defaults.forwardTo, sample.forwardTo);
    EXPECT_EQ(WriteParameters(defaults.parameters), WriteParameters(sample.parameters));
  }
}

namespace disc
{
  TEST(Configuration, NodeIdAndLeaseForSeveralNodes)
  {
    const Configuration defaults = ParseConfiguration(JsonText("{}"));
    EXPECT_EQ("", defaults.nodeId);  // filled by the plugin with DefaultNodeId
    EXPECT_EQ(60, defaults.leaseSeconds);
    const Configuration set = ParseConfiguration(JsonText(R"({"NodeId": "gpu-1.site_a:8042", "LeaseSeconds": 20})"));
    EXPECT_EQ("gpu-1.site_a:8042", set.nodeId);
    EXPECT_EQ(20, set.leaseSeconds);
    EXPECT_NE(std::string::npos, ErrorOf(R"({"NodeId": "a b"})").find("DISC.NodeId"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"NodeId": 3})").find("DISC.NodeId"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"LeaseSeconds": 2})").find("DISC.LeaseSeconds"));
    EXPECT_EQ("host-7:8042", DefaultNodeId("host-7", 8042));
    EXPECT_EQ("orthanc:9000", DefaultNodeId("", 9000));
  }

  TEST(Configuration, TheTwoNodeSamplesAreValidAndDiffer)
  {
    std::string nodes[2];
    for (int n = 0; n < 2; n++)
    {
      std::ifstream file(std::string(DISC_SOURCE_DIR "/Resources/Deployment/orthanc-node-") + "ab"[n] + ".json");
      ASSERT_TRUE(file.good());
      std::stringstream text;
      text << file.rdbuf();
      const Json::Value orthanc = JsonText(text.str());
      EXPECT_TRUE(orthanc["CheckRevisions"].asBool());
      EXPECT_FALSE(orthanc["PostgreSQL"]["Lock"].asBool());
      EXPECT_TRUE(orthanc["PostgreSQL"]["EnableIndex"].asBool());
      nodes[n] = ParseConfiguration(orthanc["DISC"]).nodeId;
    }
    EXPECT_FALSE(nodes[0].empty());
    EXPECT_NE(nodes[0], nodes[1]);
  }
}
