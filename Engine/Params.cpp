#include "Params.h"

#include "Exception.h"
#include "Excerpt.h"
#include "ParamTable.h"

#include <algorithm>
#include <type_traits>

namespace disc
{
  namespace
  {
    void Require(bool condition, const std::string& message)
    {
      if (!condition)
      {
        throw Exception(ErrorKind::BadParameter, message);
      }
    }

    // Each value against its range in the parameter table.
    struct RangeCheck
    {
      template <typename T>
      void operator()(const ParamKey& key, const T& value, const Range& range) const
      {
        const std::string name = key.key;
        if constexpr (std::is_same_v<T, int>)
        {
          Require(range.Contains(value), name + " " + range.Requirement(true));
        }
        else if constexpr (std::is_same_v<T, double>)
        {
          if (std::isnan(value) && key.autoMeaning)
          {
            return;  // derived when the run starts
          }
          Require(std::isfinite(value) && range.Contains(value),
                  name + " " + range.Requirement(false) +
                    (key.autoMeaning ? std::string(" (or null: ") + key.autoMeaning + ")" : ""));
        }
        else if constexpr (std::is_same_v<T, std::array<int, 3>>)
        {
          for (int v : value)
          {
            Require(range.Contains(v), name + " " + range.Requirement(true));
          }
        }
      }
    };
  }

  RegistrationParams PaperParams()
  {
    RegistrationParams p;
    p.smoothingSigma = 1.5;
    p.intensityDifferenceThreshold = 0.0;
    p.hu0Floor = 0.0;
    p.aMinFactor = 0.5;
    p.aMaxFactor = 1.5;
    p.ctBlurMm = 0.0;
    p.shadingSigmaMm = 0.0;
    p.fovMarginMm = 0.0;
    p.stopRelative = 0.0;
    p.fullLevelStopWindow = 0;
    p.fillH = 100.0;
    return p;
  }

  void RegistrationParams::Validate() const
  {
    VisitParameters(*this, RangeCheck());
    Require(std::isnan(aMin) || std::isnan(aMax) || aMin < aMax, "AMin must be below AMax");
    Require(aMinFactor < aMaxFactor, "AMinFactor must be below AMaxFactor");
  }

  int RegistrationParams::StopWindowOfLevel(int level) const
  {
    return level == 0 ? std::max(stopWindow, fullLevelStopWindow) : stopWindow;
  }

  const char* ToString(Mode mode)
  {
    return mode == Mode::Disc ? "disc" : "demons";
  }

  const char* ToString(ForceType force)
  {
    switch (force)
    {
      case ForceType::Passive:
        return "passive";
      case ForceType::Active:
        return "active";
      default:
        return "double";
    }
  }

  const char* ToString(DeviceChoice device)
  {
    switch (device)
    {
      case DeviceChoice::Cpu:
        return "cpu";
      case DeviceChoice::Cuda:
        return "cuda";
      default:
        return "auto";
    }
  }

  Mode ParseMode(const std::string& text)
  {
    if (text == "disc")
    {
      return Mode::Disc;
    }
    if (text == "demons")
    {
      return Mode::Demons;
    }
    throw Exception(ErrorKind::BadParameter, "Mode must be \"disc\" or \"demons\", not \"" + Excerpt(text) + "\"");
  }

  ForceType ParseForceType(const std::string& text)
  {
    for (ForceType f : {ForceType::Double, ForceType::Passive, ForceType::Active})
    {
      if (text == ToString(f))
      {
        return f;
      }
    }
    throw Exception(ErrorKind::BadParameter,
                    "Force must be \"double\", \"passive\" or \"active\", not \"" + Excerpt(text) + "\"");
  }

  DeviceChoice ParseDeviceChoice(const std::string& text)
  {
    for (DeviceChoice d : {DeviceChoice::Auto, DeviceChoice::Cpu, DeviceChoice::Cuda})
    {
      if (text == ToString(d))
      {
        return d;
      }
    }
    throw Exception(ErrorKind::BadParameter,
                    "Device must be \"auto\", \"cpu\" or \"cuda\", not \"" + Excerpt(text) + "\"");
  }
}
