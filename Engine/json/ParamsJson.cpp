#include "ParamsJson.h"

#include "Exception.h"
#include "JsonValues.h"
#include "ParamTable.h"

#include <set>
#include <type_traits>

namespace disc
{
  namespace
  {
    [[noreturn]] void Fail(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }

    // "Rigid.Levels" -> {"Rigid", "Levels"}; a plain key has no group.
    std::pair<std::string, std::string> Split(const std::string& key)
    {
      const size_t dot = key.find('.');
      return dot == std::string::npos ? std::make_pair(std::string(), key)
                                      : std::make_pair(key.substr(0, dot), key.substr(dot + 1));
    }

    template <typename T>
    Json::Value ToJson(const T& value)
    {
      if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, int>)
      {
        return Json::Value(value);
      }
      else if constexpr (std::is_same_v<T, double>)
      {
        return FiniteOrNull(value);
      }
      else if constexpr (std::is_same_v<T, std::array<int, 3>>)
      {
        return IntArray(value);
      }
      else
      {
        return Json::Value(ToString(value));
      }
    }

    // Reads one JSON value into a field; `name` is the key as the user wrote it.
    template <typename T>
    void FromJson(const Json::Value& v, const ParamKey& key, const std::string& name, T& value)
    {
      if constexpr (std::is_same_v<T, bool>)
      {
        if (!v.isBool())
        {
          Fail(name + " must be true or false");
        }
        value = v.asBool();
      }
      else if constexpr (std::is_same_v<T, int>)
      {
        if (!v.isInt())
        {
          Fail(name + " must be an integer");
        }
        value = v.asInt();
      }
      else if constexpr (std::is_same_v<T, double>)
      {
        if (key.autoMeaning && v.isNull())
        {
          value = NAN;
        }
        else if (v.isNumeric() && !v.isBool() && std::isfinite(v.asDouble()))
        {
          value = v.asDouble();
        }
        else
        {
          Fail(name + (key.autoMeaning ? " must be a number or null" : " must be a number"));
        }
      }
      else if constexpr (std::is_same_v<T, std::array<int, 3>>)
      {
        // One integer for all axes, or [x, y, z].
        if (v.isInt())
        {
          value = {{v.asInt(), v.asInt(), v.asInt()}};
          return;
        }
        if (!v.isArray() || v.size() != 3 || !v[0].isInt() || !v[1].isInt() || !v[2].isInt())
        {
          Fail(name + " must be an integer or an array of 3 integers [x, y, z]");
        }
        for (Json::ArrayIndex a = 0; a < 3; a++)
        {
          value[a] = v[a].asInt();
        }
      }
      else
      {
        if (!v.isString())
        {
          Fail(name + " must be a string");
        }
        try
        {
          ParseInto(v.asString(), value);
        }
        catch (const Exception& e)
        {
          Fail(name + ": " + e.what());
        }
      }
    }
  }

  Json::Value ParametersToJson(const RegistrationParams& params)
  {
    Json::Value object(Json::objectValue);
    VisitParameters(params, [&](const ParamKey& key, const auto& value, const Range&) {
      const auto [group, name] = Split(key.key);
      (group.empty() ? object : object[group])[name] = ToJson(value);
    });
    return object;
  }

  void ApplyParametersJson(RegistrationParams& params, const Json::Value& object, const std::string& where,
                           bool allowDevice)
  {
    if (!object.isObject())
    {
      Fail(where + " must be a JSON object");
    }
    std::set<std::string> known;  // "Levels", "Rigid", "Rigid.Levels"
    VisitParameters(params, [&](const ParamKey& key, auto& value, const Range&) {
      const auto [group, name] = Split(key.key);
      if (!key.inConfiguration && !allowDevice)
      {
        return;
      }
      known.insert(key.key);
      known.insert(group.empty() ? name : group);
      const Json::Value* holder = &object;
      if (!group.empty())
      {
        if (!object.isMember(group))
        {
          return;
        }
        holder = &object[group];
        if (!holder->isObject())
        {
          Fail(where + "." + group + " must be a JSON object");
        }
      }
      if (holder->isMember(name))
      {
        FromJson((*holder)[name], key, where + "." + key.key, value);
      }
    });
    for (const std::string& name : object.getMemberNames())
    {
      if (!known.count(name))
      {
        Fail(where + "." + name + ": unknown key");
      }
      if (object[name].isObject())
      {
        for (const std::string& inner : object[name].getMemberNames())
        {
          if (!known.count(name + "." + inner))
          {
            Fail(where + "." + name + "." + inner + ": unknown key");
          }
        }
      }
    }
    try
    {
      params.Validate();
    }
    catch (const Exception& e)
    {
      // Validate names the key as the table spells it; prefix where it was written.
      Fail(where + "." + e.what());
    }
  }
}
