#pragma once
// The numeric values of the command-line tools' options, parsed one way for all of them: the
// whole text must be a finite number, else disc::Exception(BadParameter) names the option.
#include <string>

namespace disc
{
  namespace cli
  {
    // Integers beyond this are refused, so a value always fits an int.
    constexpr int kLargestInteger = 1000000000;

    double ParseDouble(const std::string& option, const std::string& text);

    // A whole number in [minimum, kLargestInteger]; "1e3" is accepted as 1000.
    int ParseInt(const std::string& option, const std::string& text, int minimum = -kLargestInteger);
  }
}
