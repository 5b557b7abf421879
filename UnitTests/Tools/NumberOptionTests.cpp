// disc::cli, the numeric option values shared by the command-line tools.
#include "Exception.h"
#include "NumberOption.h"

#include <gtest/gtest.h>

namespace disc
{
  namespace
  {
    // The message of the BadParameter exception thrown by parse, or "" when none is.
    template <typename Parse>
    std::string BadParameterMessage(Parse parse)
    {
      try
      {
        parse();
      }
      catch (const Exception& e)
      {
        EXPECT_EQ(e.GetKind(), ErrorKind::BadParameter);
        return e.what();
      }
      return "";
    }
  }

  TEST(NumberOption, ValidNumbersParse)
  {
    EXPECT_DOUBLE_EQ(cli::ParseDouble("--sigma", "1.5"), 1.5);
    EXPECT_DOUBLE_EQ(cli::ParseDouble("--hu0", "-2e2"), -200);
    EXPECT_EQ(cli::ParseInt("--levels", "3"), 3);
    EXPECT_EQ(cli::ParseInt("--views", "1e3", 8), 1000);
  }

  TEST(NumberOption, TrailingGarbageIsRejected)
  {
    EXPECT_EQ(BadParameterMessage([] { cli::ParseDouble("--sigma", "1.5x"); }),
              "--sigma expects a number, not \"1.5x\"");
    EXPECT_EQ(BadParameterMessage([] { cli::ParseInt("--levels", "2 "); }), "--levels expects a number, not \"2 \"");
  }

  TEST(NumberOption, EmptyTextIsRejected)
  {
    EXPECT_EQ(BadParameterMessage([] { cli::ParseDouble("--spr", ""); }), "--spr expects a number, not \"\"");
    EXPECT_EQ(BadParameterMessage([] { cli::ParseInt("--threads", ""); }), "--threads expects a number, not \"\"");
  }

  TEST(NumberOption, NonFiniteAndNonIntegerValuesAreRejected)
  {
    EXPECT_EQ(BadParameterMessage([] { cli::ParseDouble("--arc", "inf"); }), "--arc expects a number, not \"inf\"");
    EXPECT_EQ(BadParameterMessage([] { cli::ParseInt("--levels", "2.5"); }),
              "--levels expects an integer, not \"2.5\"");
    EXPECT_EQ(BadParameterMessage([] { cli::ParseInt("--views", "4", 8); }),
              "--views expects an integer >= 8, not \"4\"");
  }
}
