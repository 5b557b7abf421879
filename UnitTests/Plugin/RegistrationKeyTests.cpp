#include "RegistrationKey.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    Json::Value Parameters(int levels, const std::string& device = "cpu")
    {
      Json::Value p(Json::objectValue);
      p["Levels"] = levels;
      p["Mode"] = "disc";
      p["Device"] = device;
      return p;
    }
  }

  TEST(RegistrationKey, NamesTheContent)
  {
    const RegistrationKey key = MakeRegistrationKey("ct", "cbct", "rt", Parameters(2), 68);
    EXPECT_EQ(key, MakeRegistrationKey("ct", "cbct", "rt", Parameters(2), 68));
    EXPECT_FALSE(key == MakeRegistrationKey("ct2", "cbct", "rt", Parameters(2), 68));
    EXPECT_FALSE(key == MakeRegistrationKey("ct", "cbct2", "rt", Parameters(2), 68));
    EXPECT_FALSE(key == MakeRegistrationKey("ct", "cbct", "", Parameters(2), 68));
    EXPECT_FALSE(key == MakeRegistrationKey("ct", "cbct", "rt", Parameters(3), 68));
    // Fields do not run into each other.
    EXPECT_FALSE(MakeRegistrationKey("a", "bc", "", Parameters(2), 1) == MakeRegistrationKey("ab", "c", "", Parameters(2), 1));
  }

  TEST(RegistrationKey, TheInstanceCountChangesTheKeyButNotTheBase)
  {
    const RegistrationKey seven = MakeRegistrationKey("ct", "cbct", "rt", Parameters(2), 7);
    const RegistrationKey fourteen = MakeRegistrationKey("ct", "cbct", "rt", Parameters(2), 14);
    EXPECT_FALSE(seven == fourteen);
    EXPECT_EQ(seven.base, fourteen.base);
    EXPECT_EQ(seven.base + "-7", seven.text);
  }

  TEST(RegistrationKey, TheDeviceDoesNotMatter)
  {
    EXPECT_EQ(MakeRegistrationKey("ct", "cbct", "rt", Parameters(2, "cpu"), 7),
              MakeRegistrationKey("ct", "cbct", "rt", Parameters(2, "cuda"), 7));
  }
}
