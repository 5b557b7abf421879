// The parameter table: validation against its ranges, and the README's table derived from it.
#include "Exception.h"
#include "ParamTable.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

namespace disc
{
  namespace
  {
    std::string ValidationError(const RegistrationParams& params)
    {
      try
      {
        params.Validate();
      }
      catch (const Exception& e)
      {
        EXPECT_EQ(ErrorKind::BadParameter, e.GetKind());
        return e.what();
      }
      return "";
    }
  }

  TEST(ParamTable, KeysAndOptionsAreUnique)
  {
    std::set<std::string> keys;
    std::set<std::string> options;
    const RegistrationParams defaults;
    VisitParameters(defaults, [&](const ParamKey& key, const auto&, const Range&) {
      EXPECT_TRUE(keys.insert(key.key).second) << key.key;
      EXPECT_TRUE(options.insert(key.option).second) << key.option;
      EXPECT_EQ(0u, std::string(key.option).rfind("--", 0)) << key.option;
    });
    EXPECT_GE(keys.size(), 25u);
  }

  TEST(ParamTable, ValidateChecksEveryRange)
  {
    EXPECT_EQ("", ValidationError(RegistrationParams()));
    RegistrationParams p;
    p.levels = 7;
    EXPECT_EQ("Levels must be between 1 and 6", ValidationError(p));
    p = RegistrationParams();
    p.smoothingSigma = 11;
    EXPECT_EQ("SmoothingSigma must be in [0, 10]", ValidationError(p));
    p = RegistrationParams();
    p.hu0 = -1;
    EXPECT_EQ("HU0 must be > 0 (or null: max(2·|ΔHU|, HU0Floor))", ValidationError(p));
    p = RegistrationParams();
    p.fillRadius = {{3, 11, 1}};
    EXPECT_EQ("FillRadius must be between 1 and 10", ValidationError(p));
    p = RegistrationParams();
    p.rigid.samplingFraction = 0;
    EXPECT_EQ("Rigid.SamplingFraction must be in (0, 1]", ValidationError(p));
    p = RegistrationParams();
    p.cbctPaddingValue = INFINITY;
    EXPECT_EQ("CbctPaddingValue must be a finite number (or null: the volume's minimum)", ValidationError(p));
    p = RegistrationParams();
    p.aMinFactor = 2;
    EXPECT_EQ("AMinFactor must be below AMaxFactor", ValidationError(p));
  }

  TEST(ParamTable, ValuesReadAsTheDocumentationShowsThem)
  {
    const RegistrationParams defaults;
    EXPECT_EQ("disc", ValueText(defaults, "Mode"));
    EXPECT_EQ("0.0001", ValueText(defaults, "StopEpsilon"));
    EXPECT_EQ("3,3,1", ValueText(defaults, "FillRadius"));
    EXPECT_EQ("on", ValueText(defaults, "Rigid.Enabled"));
    EXPECT_EQ("max(2·|ΔHU|, HU0Floor)", ValueText(defaults, "HU0"));
    EXPECT_THROW(ValueText(defaults, "NoSuchKey"), Exception);
  }

  TEST(ParamTable, TheReadmeShowsTheTable)
  {
    std::ifstream file(DISC_SOURCE_DIR "/README.md");
    ASSERT_TRUE(file.good());
    std::stringstream text;
    text << file.rdbuf();
    EXPECT_NE(std::string::npos, text.str().find(ParametersMarkdownTable()))
      << "README.md's parameter table is out of date; paste the output of disc-register --parameter-table:\n"
      << ParametersMarkdownTable();
  }
}
