#include "RegistrationRequest.h"

#include "Exception.h"
#include "FakeStore.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    class RegistrationRequestTest : public ::testing::Test
    {
    protected:
      void SetUp() override
      {
        config_ = DefaultConfiguration();
        config_.parameters.maxIterationsPerLevel = 77;
        store_.AddSeries("ct", "p1", "CT", "Planning");
        store_.AddSeries("cbct", "p1", "CT", "CBCT", "Varian Medical Systems");
        store_.AddSeries("mr", "p1", "MR", "T2");
        store_.AddSeries("cbct-p2", "p2", "CT", "CBCT", "Varian Medical Systems");
        store_.AddSeries("ct-bare", "p1", "CT", "Planning, no structures");
        store_.AddStructureSet("rt", "p1", "1.2.3.ct");
        store_.AddStructureSet("rt-other-ct", "p1", "1.2.3.ct-bare-not");
        store_.AddStructureSet("rt-p2", "p2", "1.2.3.ct");
      }

      // The message of the Exception `body` throws ("" when accepted).
      std::string ErrorOf(const std::string& body)
      {
        try
        {
          ParseRegistrationRequest(body, store_, config_);
        }
        catch (const Exception& e)
        {
          return e.what();
        }
        return "";
      }

      FakeStore store_;
      Configuration config_;
    };
  }

  TEST_F(RegistrationRequestTest, MinimalRequestUsesConfiguredParametersAndTheCtsRtstruct)
  {
    const RegistrationRequest r = ParseRegistrationRequest(R"({"CT": "ct", "CBCT": "cbct"})", store_, config_);
    EXPECT_EQ("ct", r.ct.id);
    EXPECT_EQ("cbct", r.cbct.id);
    ASSERT_TRUE(r.structureSet.has_value());
    EXPECT_EQ("rt", r.structureSet->instanceId);
    EXPECT_EQ(77, r.parameters.maxIterationsPerLevel);
    EXPECT_FALSE(r.synchronous);
    EXPECT_EQ(0, r.priority);
  }

  TEST_F(RegistrationRequestTest, OptionsAndOverrides)
  {
    const RegistrationRequest r = ParseRegistrationRequest(
      R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": null, "Synchronous": true, "Priority": 7,
          "Parameters": {"MaxIterationsPerLevel": 5, "Device": "cpu", "Rigid": {"Enabled": false}}})",
      store_, config_);
    EXPECT_FALSE(r.structureSet.has_value());
    EXPECT_TRUE(r.synchronous);
    EXPECT_EQ(7, r.priority);
    EXPECT_EQ(5, r.parameters.maxIterationsPerLevel);
    EXPECT_EQ(DeviceChoice::Cpu, r.parameters.device);
    EXPECT_FALSE(r.parameters.rigid.enabled);
  }

  TEST_F(RegistrationRequestTest, MalformedBodies)
  {
    EXPECT_NE(std::string::npos, ErrorOf("{\"CT\": ").find("not valid JSON"));
    EXPECT_NE(std::string::npos, ErrorOf("").find("not valid JSON"));
    EXPECT_NE(std::string::npos, ErrorOf("[1, 2]").find("JSON object"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CBCT": "cbct"})").find("Missing \"CT\""));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": 3, "CBCT": "cbct"})").find("\"CT\" must be"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "Cbct": "x"})").find("Unknown key \"Cbct\""));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "Synchronous": "yes"})").find("Synchronous"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "Priority": 1.5})").find("Priority"));
  }

  TEST_F(RegistrationRequestTest, BadParametersNameTheKey)
  {
    EXPECT_EQ("Parameters.Iterations: unknown key",
              ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "Parameters": {"Iterations": 3}})"));
    EXPECT_NE(std::string::npos,
              ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "Parameters": {"Levels": 0}})").find("Parameters.Levels"));
  }

  TEST_F(RegistrationRequestTest, ResourcesAreChecked)
  {
    EXPECT_EQ("Unknown CT series: nope", ErrorOf(R"({"CT": "nope", "CBCT": "cbct"})"));
    EXPECT_EQ("Unknown CBCT series: nope", ErrorOf(R"({"CT": "ct", "CBCT": "nope"})"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "mr", "CBCT": "cbct"})").find("is not a CT (modality \"MR\")"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct-p2"})").find("different patients"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "ct"})").find("same series"));
  }

  TEST_F(RegistrationRequestTest, RtstructIsChecked)
  {
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct-bare", "CBCT": "cbct"})").find("Missing RTSTRUCT"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": "gone"})").find("Missing RTSTRUCT"));
    EXPECT_NE(std::string::npos,
              ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": "rt-other-ct"})").find("does not reference the CT"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": "rt-p2"})").find("another patient"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": 4})").find("\"RTSTRUCT\" must be"));
    EXPECT_EQ("", ErrorOf(R"({"CT": "ct", "CBCT": "cbct", "RTSTRUCT": "rt"})"));
    EXPECT_EQ("", ErrorOf(R"({"CT": "ct-bare", "CBCT": "cbct", "RTSTRUCT": null})"));
  }
}
