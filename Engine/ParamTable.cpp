#include "ParamTable.h"

#include "Exception.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <type_traits>

namespace disc
{
  namespace
  {
    std::string Number(double value)
    {
      char text[32];
      std::snprintf(text, sizeof(text), "%g", value);
      return text;
    }

    // Markdown table cells must not hold a bare '|'.
    std::string Cell(const std::string& text)
    {
      std::string out;
      for (char c : text)
      {
        if (c == '|')
        {
          out += '\\';
        }
        out += c;
      }
      return out;
    }

    template <typename T>
    std::string Text(const ParamKey& key, const T& value)
    {
      if constexpr (std::is_same_v<T, bool>)
      {
        return value ? "on" : "off";
      }
      else if constexpr (std::is_same_v<T, int>)
      {
        return std::to_string(value);
      }
      else if constexpr (std::is_same_v<T, double>)
      {
        return std::isnan(value) && key.autoMeaning ? key.autoMeaning : Number(value);
      }
      else if constexpr (std::is_same_v<T, std::array<int, 3>>)
      {
        return std::to_string(value[0]) + "," + std::to_string(value[1]) + "," + std::to_string(value[2]);
      }
      else
      {
        return ToString(value);
      }
    }
  }

  bool Range::Contains(double value) const
  {
    return (minExclusive ? value > min : value >= min) && value <= max;
  }

  std::string Range::Requirement(bool integer) const
  {
    const bool bounded = std::isfinite(max);
    if (!std::isfinite(min))
    {
      return bounded ? "must be <= " + Number(max) : "must be a finite number";
    }
    if (bounded)
    {
      if (integer && !minExclusive)
      {
        return "must be between " + Number(min) + " and " + Number(max);
      }
      return std::string("must be in ") + (minExclusive ? "(" : "[") + Number(min) + ", " + Number(max) + "]";
    }
    if (minExclusive)
    {
      return "must be > " + Number(min);
    }
    return integer ? "must be at least " + Number(min) : "must be >= " + Number(min);
  }

  std::string ValueText(const RegistrationParams& params, const std::string& key)
  {
    std::string text;
    bool found = false;
    VisitParameters(params, [&](const ParamKey& k, const auto& value, const Range&) {
      if (key == k.key)
      {
        text = Text(k, value);
        found = true;
      }
    });
    if (!found)
    {
      throw Exception(ErrorKind::Internal, "no parameter " + key);
    }
    return text;
  }

  std::string ParametersMarkdownTable()
  {
    const RegistrationParams defaults;
    std::ostringstream table;
    table << "| key (`orthanc.json` / REST) | CLI | default | meaning |\n"
          << "| --- | --- | --- | --- |\n";
    VisitParameters(defaults, [&](const ParamKey& k, const auto& value, const Range&) {
      table << "| " << k.key << " | `" << k.option << "` | " << Cell(Text(k, value)) << " | " << Cell(k.help)
            << " |\n";
    });
    return table.str();
  }
}
