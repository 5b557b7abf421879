// The registration parameters' options shared by disc-register and disc-report, and the presets.
#include "Exception.h"
#include "ParameterOptions.h"

#include <gtest/gtest.h>

#include <vector>

namespace disc
{
  namespace
  {
    // Applies `arguments` as a tool's loop would; returns how many were parameter options.
    int Apply(RegistrationParams& params, const std::vector<std::string>& arguments)
    {
      int matched = 0;
      for (size_t i = 0; i < arguments.size(); i++)
      {
        auto next = [&](const char*) { return arguments.at(++i); };
        matched += cli::ApplyParameterOption(params, arguments[i], next) ? 1 : 0;
      }
      return matched;
    }
  }

  TEST(ParameterOptions, EveryKindOfParameterTakesItsOption)
  {
    RegistrationParams p;
    EXPECT_EQ(Apply(p, {"--sigma", "2.5", "--levels", "3", "--patch-radius", "2,2,1", "--no-rigid", "--mode",
                        "demons", "--ct-blur", "1.2"}),
              6);
    EXPECT_DOUBLE_EQ(p.smoothingSigma, 2.5);
    EXPECT_EQ(p.levels, 3);
    EXPECT_EQ(p.patchRadius, (std::array<int, 3>{{2, 2, 1}}));
    EXPECT_FALSE(p.rigid.enabled);
    EXPECT_EQ(p.mode, Mode::Demons);
    EXPECT_DOUBLE_EQ(p.ctBlurMm, 1.2);
  }

  TEST(ParameterOptions, OtherOptionsAreLeftToTheTool)
  {
    RegistrationParams p;
    EXPECT_EQ(Apply(p, {"--out", "x", "--seeds"}), 0);
    EXPECT_THROW(Apply(p, {"--sigma", "soft"}), Exception);
  }

  TEST(ParameterOptions, ThePaperPresetIsThePublishedMethod)
  {
    const RegistrationParams paper = cli::PresetParams("--preset", "paper");
    EXPECT_DOUBLE_EQ(paper.smoothingSigma, 1.5);
    EXPECT_DOUBLE_EQ(paper.intensityDifferenceThreshold, 0.0);
    EXPECT_DOUBLE_EQ(paper.hu0Floor, 0.0);
    EXPECT_DOUBLE_EQ(paper.ctBlurMm, 0.0);
    EXPECT_DOUBLE_EQ(paper.fovMarginMm, 0.0);
    EXPECT_DOUBLE_EQ(paper.stopRelative, 0.0);  // the published stopping rule alone
    EXPECT_EQ(paper.levels, 2);
    EXPECT_EQ(paper.patchRadius, (std::array<int, 3>{{1, 1, 1}}));
    EXPECT_EQ(paper.fillRadius, (std::array<int, 3>{{3, 3, 1}}));
    EXPECT_DOUBLE_EQ(paper.aMinFactor, 0.5);
    EXPECT_DOUBLE_EQ(paper.aMaxFactor, 1.5);
    EXPECT_DOUBLE_EQ(paper.stopEpsilon, 1e-4);
    EXPECT_EQ(paper.stopWindow, 10);
    EXPECT_EQ(paper.StopWindowOfLevel(0), 10);  // the same window on every level
    EXPECT_NO_THROW(paper.Validate());
    const RegistrationParams defaults = cli::PresetParams("--preset", "defaults");
    EXPECT_DOUBLE_EQ(defaults.smoothingSigma, RegistrationParams().smoothingSigma);
    EXPECT_THROW(cli::PresetParams("--preset", "fast"), Exception);
  }
}
