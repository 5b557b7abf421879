#include "ParameterOptions.h"

#include "Exception.h"
#include "NumberOption.h"
#include "ParamTable.h"

#include <sstream>
#include <type_traits>
#include <vector>

namespace disc
{
  namespace cli
  {
    namespace
    {
      // "r" for all three axes or "rx,ry,rz".
      std::array<int, 3> ToTriplet(const std::string& option, const std::string& text)
      {
        std::vector<std::string> parts;
        std::stringstream stream(text);
        for (std::string part; std::getline(stream, part, ',');)
        {
          parts.push_back(part);
        }
        if (parts.size() == 1)
        {
          const int r = ParseInt(option, parts[0]);
          return {{r, r, r}};
        }
        if (parts.size() != 3)
        {
          throw Exception(ErrorKind::BadParameter, option + " expects r or rx,ry,rz, not \"" + text + "\"");
        }
        return {{ParseInt(option, parts[0]), ParseInt(option, parts[1]), ParseInt(option, parts[2])}};
      }
    }

    bool ApplyParameterOption(RegistrationParams& params, const std::string& option,
                              const std::function<std::string(const char* placeholder)>& next)
    {
      bool matched = false;
      VisitParameters(params, [&](const ParamKey& key, auto& field, const Range&) {
        using T = std::decay_t<decltype(field)>;
        if (matched || option != key.option)
        {
          return;
        }
        matched = true;
        if constexpr (std::is_same_v<T, bool>)
        {
          field = false;  // the table's flags turn an option off
        }
        else if constexpr (std::is_same_v<T, int>)
        {
          field = ParseInt(option, next(key.value));
        }
        else if constexpr (std::is_same_v<T, double>)
        {
          field = ParseDouble(option, next(key.value));
        }
        else if constexpr (std::is_same_v<T, std::array<int, 3>>)
        {
          field = ToTriplet(option, next(key.value));
        }
        else
        {
          ParseInto(next(key.value), field);
        }
      });
      return matched;
    }

    RegistrationParams PresetParams(const std::string& option, const std::string& name)
    {
      if (name == "paper")
      {
        return PaperParams();
      }
      if (name != "defaults")
      {
        throw Exception(ErrorKind::BadParameter, option + " must be paper or defaults, not \"" + name + "\"");
      }
      return RegistrationParams();
    }
  }
}
