#include "CaseMetricsJson.h"

#include "JsonValues.h"

namespace disc
{
  namespace
  {
    Json::Value RigidMetrics(const RigidResult& rigid)
    {
      Json::Value v(Json::objectValue);
      v["Initialization"] = rigid.initialization;
      v["MetricValue"] = FiniteOrNull(rigid.metricValue);
      v["IterationsPerLevel"] = IntArray(rigid.iterationsPerLevel);
      v["RotationDegrees"] = FiniteOrNull(rigid.transform.RotationAngleDegrees());
      Json::Value& t = v["TranslationMm"];
      for (double c : rigid.transform.translation)
      {
        t.append(c);
      }
      v["Seconds"] = rigid.seconds;
      return v;
    }

    Json::Value DeformableMetrics(const RegistrationResult& r, const Mask& valid)
    {
      Json::Value v(Json::objectValue);
      v["Backend"] = r.backend;
      v["IterationsPerLevel"] = IntArray(r.iterationsPerLevel);
      v["DeltaHU"] = FiniteOrNull(r.deltaHU);
      v["HU0"] = FiniteOrNull(r.hu0);
      v["MedianA"] = FiniteOrNull(r.medianA);
      v["AMin"] = FiniteOrNull(r.aMin);
      v["AMax"] = FiniteOrNull(r.aMax);
      v["FinalL"] = r.log.empty() ? Json::Value(Json::nullValue) : FiniteOrNull(r.log.back().l);
      size_t usable = 0;
      for (uint8_t m : valid.voxels)
      {
        usable += m != 0;
      }
      v["ValidFraction"] = valid.voxels.empty() ? 0.0 : static_cast<double>(usable) / valid.voxels.size();
      v["Seconds"] = r.seconds;
      return v;
    }
  }

  Json::Value CaseMetricsJson(const CaseResult& result, const std::vector<Structure>* ctStructures)
  {
    Json::Value metrics(Json::objectValue);
    metrics["Rigid"] = RigidMetrics(result.rigid);
    metrics["Deformable"] = DeformableMetrics(result.registration, result.valid);
    Json::Value& structures = metrics["Structures"] = Json::Value(Json::arrayValue);
    for (size_t n = 0; ctStructures && n < ctStructures->size() && n < result.structures.size(); n++)
    {
      Json::Value m(Json::objectValue);
      m["Name"] = (*ctStructures)[n].name;
      m["ContoursOnCT"] = static_cast<Json::UInt64>((*ctStructures)[n].contours.size());
      m["ContoursOnCBCT"] = static_cast<Json::UInt64>(result.structures[n].contours.size());
      structures.append(m);
    }
    return metrics;
  }

  Json::Value StageSecondsJson(const StageSeconds& seconds)
  {
    Json::Value out(Json::objectValue);
    for (const auto& [stage, s] : seconds.entries)
    {
      out[ToString(stage)] = s;
    }
    return out;
  }
}
