#include "ParamsJson.h"

#include "JsonValues.h"

#include <cmath>

namespace disc
{
  namespace
  {
    Json::Value AutoOrNumber(double value)
    {
      return std::isnan(value) ? Json::Value(Json::nullValue) : Json::Value(value);
    }
  }

  Json::Value ParametersToJson(const RegistrationParams& params)
  {
    Json::Value v(Json::objectValue);
    v["Mode"] = ToString(params.mode);
    v["Force"] = ToString(params.force);
    v["Device"] = ToString(params.device);
    v["Levels"] = params.levels;
    v["MaxIterationsPerLevel"] = params.maxIterationsPerLevel;
    v["StopEpsilon"] = params.stopEpsilon;
    v["StopWindow"] = params.stopWindow;
    v["SmoothingSigma"] = params.smoothingSigma;
    v["IntensityDifferenceThreshold"] = params.intensityDifferenceThreshold;
    v["GlobalShift"] = params.globalShift;
    v["PatchRadius"] = IntArray(params.patchRadius);
    v["FillRadius"] = IntArray(params.fillRadius);
    v["FillH"] = params.fillH;
    v["HU0"] = AutoOrNumber(params.hu0);
    v["HU0Floor"] = params.hu0Floor;
    v["AMin"] = AutoOrNumber(params.aMin);
    v["AMax"] = AutoOrNumber(params.aMax);
    v["AMinFactor"] = params.aMinFactor;
    v["AMaxFactor"] = params.aMaxFactor;
    v["CbctPaddingValue"] = AutoOrNumber(params.cbctPaddingValue);
    Json::Value& rigid = v["Rigid"];
    rigid["Enabled"] = params.rigid.enabled;
    rigid["Levels"] = params.rigid.levels;
    rigid["IterationsPerLevel"] = params.rigid.iterationsPerLevel;
    rigid["SamplingFraction"] = params.rigid.samplingFraction;
    rigid["HistogramBins"] = params.rigid.histogramBins;
    return v;
  }
}
