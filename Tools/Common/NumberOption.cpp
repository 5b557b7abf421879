#include "NumberOption.h"

#include "Exception.h"

#include <cmath>

namespace disc
{
  namespace cli
  {
    double ParseDouble(const std::string& option, const std::string& text)
    {
      size_t used = 0;
      double value = NAN;
      try
      {
        value = std::stod(text, &used);
      }
      catch (const std::exception&)
      {
        used = 0;
      }
      if (used == 0 || used != text.size() || !std::isfinite(value))
      {
        throw Exception(ErrorKind::BadParameter, option + " expects a number, not \"" + text + "\"");
      }
      return value;
    }

    int ParseInt(const std::string& option, const std::string& text, int minimum)
    {
      const double value = ParseDouble(option, text);
      if (value != std::floor(value) || std::abs(value) > kLargestInteger)
      {
        throw Exception(ErrorKind::BadParameter, option + " expects an integer, not \"" + text + "\"");
      }
      if (value < minimum)
      {
        throw Exception(ErrorKind::BadParameter,
                        option + " expects an integer >= " + std::to_string(minimum) + ", not \"" + text + "\"");
      }
      return static_cast<int>(value);
    }
  }
}
