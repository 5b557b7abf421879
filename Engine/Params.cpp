#include "Params.h"

#include "Exception.h"

namespace disc
{
  namespace
  {
    void Require(bool condition, const char* message)
    {
      if (!condition)
      {
        throw Exception(ErrorKind::BadParameter, message);
      }
    }

    bool IsAutoOrPositive(double value)
    {
      return std::isnan(value) || (value > 0 && std::isfinite(value));
    }
  }

  void RegistrationParams::Validate() const
  {
    Require(levels >= 1 && levels <= 6, "Levels must be between 1 and 6");
    Require(maxIterationsPerLevel >= 1, "MaxIterationsPerLevel must be at least 1");
    Require(stopEpsilon >= 0 && std::isfinite(stopEpsilon), "StopEpsilon must be >= 0");
    Require(stopWindow >= 1, "StopWindow must be at least 1");
    Require(smoothingSigma >= 0 && smoothingSigma <= 10, "SmoothingSigma must be in [0, 10] voxels");
    for (int a = 0; a < 3; a++)
    {
      Require(patchRadius[a] >= 1 && patchRadius[a] <= 5, "PatchRadius must be in [1, 5]");
      Require(fillRadius[a] >= 1 && fillRadius[a] <= 10, "FillRadius must be in [1, 10]");
    }
    Require(intensityDifferenceThreshold >= 0 && std::isfinite(intensityDifferenceThreshold),
            "IntensityDifferenceThreshold must be >= 0");
    Require(fillH > 0 && std::isfinite(fillH), "FillH must be > 0");
    Require(IsAutoOrPositive(hu0), "HU0 must be > 0 (or unset for 2 x dHU)");
    Require(hu0Floor >= 0 && std::isfinite(hu0Floor), "HU0Floor must be >= 0");
    Require(IsAutoOrPositive(aMin), "AMin must be > 0 (or unset)");
    Require(IsAutoOrPositive(aMax), "AMax must be > 0 (or unset)");
    Require(std::isnan(aMin) || std::isnan(aMax) || aMin < aMax, "AMin must be below AMax");
    Require(aMinFactor > 0 && aMinFactor < aMaxFactor, "AMinFactor must be > 0 and below AMaxFactor");
    Require(rigid.levels >= 1 && rigid.levels <= 5, "Rigid.Levels must be between 1 and 5");
    Require(rigid.iterationsPerLevel >= 1, "Rigid.IterationsPerLevel must be at least 1");
    Require(rigid.samplingFraction > 0 && rigid.samplingFraction <= 1,
            "Rigid.SamplingFraction must be in (0, 1]");
    Require(rigid.histogramBins >= 8 && rigid.histogramBins <= 512,
            "Rigid.HistogramBins must be in [8, 512]");
    Require(rigid.finestSpacingMm >= 0.25 && rigid.finestSpacingMm <= 20,
            "Rigid.FinestSpacingMm must be in [0.25, 20]");
    Require(rigid.samplesPerLevel >= 1000 && rigid.samplesPerLevel <= 10000000,
            "Rigid.SamplesPerLevel must be in [1000, 10000000]");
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
    throw Exception(ErrorKind::BadParameter, "Mode must be \"disc\" or \"demons\", not \"" + text + "\"");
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
                    "Force must be \"double\", \"passive\" or \"active\", not \"" + text + "\"");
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
                    "Device must be \"auto\", \"cpu\" or \"cuda\", not \"" + text + "\"");
  }
}
