// RegistrationParams to and from JSON with the parameter table's keys.
#include "Exception.h"
#include "JsonText.h"
#include "ParamsJson.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    std::string ErrorOf(const std::string& object)
    {
      RegistrationParams params;
      try
      {
        ApplyParametersJson(params, JsonText(object), "P", true);
      }
      catch (const Exception& e)
      {
        EXPECT_EQ(ErrorKind::BadParameter, e.GetKind());
        return e.what();
      }
      return "";
    }
  }

  TEST(ParamsJson, NullMeansDerivedThreshold)
  {
    RegistrationParams params;
    params.hu0 = 100;
    ApplyParametersJson(params, JsonText(R"({"HU0": null})"), "Parameters", false);
    EXPECT_TRUE(std::isnan(params.hu0));
  }

  TEST(ParamsJson, DeviceOnlyWhereAllowed)
  {
    RegistrationParams params;
    ApplyParametersJson(params, JsonText(R"({"Device": "cpu"})"), "Parameters", true);
    EXPECT_EQ(DeviceChoice::Cpu, params.device);
    EXPECT_THROW(ApplyParametersJson(params, JsonText(R"({"Device": "cpu"})"), "DISC.Parameters", false), Exception);
  }

  TEST(ParamsJson, ParametersSurviveTheirJsonForm)
  {
    RegistrationParams original;
    original.mode = Mode::Demons;
    original.levels = 4;
    original.fillRadius = {{2, 3, 4}};
    original.aMin = 0.3;
    original.rigid.enabled = false;
    original.device = DeviceChoice::Cuda;

    RegistrationParams copy;
    ApplyParametersJson(copy, ParametersToJson(original), "Parameters", true);
    EXPECT_EQ(Mode::Demons, copy.mode);
    EXPECT_EQ(4, copy.levels);
    EXPECT_EQ(original.fillRadius, copy.fillRadius);
    EXPECT_DOUBLE_EQ(0.3, copy.aMin);
    EXPECT_TRUE(std::isnan(copy.aMax));
    EXPECT_FALSE(copy.rigid.enabled);
    EXPECT_EQ(DeviceChoice::Cuda, copy.device);
  }

  TEST(ParamsJson, EveryProblemNamesTheKeyAsWritten)
  {
    EXPECT_EQ("", ErrorOf(R"({"Levels": 3, "Rigid": {"Levels": 2}})"));
    EXPECT_EQ("P.Levels must be between 1 and 6", ErrorOf(R"({"Levels": 9})"));
    EXPECT_EQ("P.Levels must be an integer", ErrorOf(R"({"Levels": 2.5})"));
    EXPECT_EQ("P.FillH must be > 0", ErrorOf(R"({"FillH": 0})"));
    EXPECT_EQ("P.FillH must be a number", ErrorOf(R"({"FillH": null})"));
    EXPECT_EQ("", ErrorOf(R"({"HU0": null})"));
    EXPECT_EQ("P.Rigid.Levels must be between 1 and 5", ErrorOf(R"({"Rigid": {"Levels": 0}})"));
    EXPECT_EQ("P.Rigid.Levls: unknown key", ErrorOf(R"({"Rigid": {"Levls": 2}})"));
    EXPECT_EQ("P.Levls: unknown key", ErrorOf(R"({"Levls": 2})"));
    EXPECT_EQ("P.Rigid must be a JSON object", ErrorOf(R"({"Rigid": 3})"));
    EXPECT_EQ("P must be a JSON object", ErrorOf("[]"));
    EXPECT_NE(std::string::npos, ErrorOf(R"({"Mode": "fast"})").find("P.Mode: Mode must be"));
    EXPECT_EQ("P.PatchRadius must be between 1 and 5", ErrorOf(R"({"PatchRadius": [1, 0, 1]})"));
    EXPECT_EQ("P.AMin must be below AMax", ErrorOf(R"({"AMin": 2, "AMax": 1})"));
  }

  TEST(ParamsJson, WritesEveryKeyOfTheTable)
  {
    const Json::Value json = ParametersToJson(RegistrationParams());
    EXPECT_EQ(2, json["Levels"].asInt());
    EXPECT_TRUE(json["HU0"].isNull());  // derived
    EXPECT_EQ("disc", json["Mode"].asString());
    EXPECT_TRUE(json["Rigid"]["Enabled"].asBool());
    EXPECT_EQ(3u, json["FillRadius"].size());
  }
}
