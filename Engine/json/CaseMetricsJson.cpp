#include "CaseMetricsJson.h"

#include "JsonValues.h"

#include <algorithm>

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

  Json::Value ConvergenceJson(const std::vector<IterationRecord>& log, size_t perLevel)
  {
    Json::Value c(Json::objectValue);
    for (const char* key : {"Level", "Iteration", "L", "MeanA", "MeanB"})
    {
      c[key] = Json::Value(Json::arrayValue);
    }
    auto append = [&](const IterationRecord& r) {
      c["Level"].append(r.level);
      c["Iteration"].append(r.iteration);
      c["L"].append(FiniteOrNull(r.l));
      c["MeanA"].append(FiniteOrNull(r.meanA));
      c["MeanB"].append(FiniteOrNull(r.meanB));
    };
    const size_t kept = std::max<size_t>(perLevel, 2);
    for (size_t first = 0; first < log.size();)
    {
      size_t end = first;
      while (end < log.size() && log[end].level == log[first].level)
      {
        end++;
      }
      const size_t n = end - first;
      if (n <= kept)
      {
        for (size_t i = first; i < end; i++)
        {
          append(log[i]);
        }
      }
      else
      {
        for (size_t i = 0; i < kept; i++)  // distinct, rising indices from 0 to n - 1
        {
          append(log[first + (i * (n - 1) + (kept - 1) / 2) / (kept - 1)]);
        }
      }
      first = end;
    }
    return c;
  }

  Json::Value CaseMetricsJson(const CaseResult& result, const std::vector<Structure>* ctStructures)
  {
    Json::Value metrics(Json::objectValue);
    metrics["Rigid"] = RigidMetrics(result.rigid);
    if (result.softTissue.points)
    {
      Json::Value& soft = metrics["Rigid"]["SoftTissueMatch"];
      soft["Delivered"] = FiniteOrNull(result.softTissue.delivered);
      soft["Rigid"] = FiniteOrNull(result.softTissue.rigid);
      soft["Points"] = static_cast<Json::UInt64>(result.softTissue.points);
    }
    metrics["Deformable"] = DeformableMetrics(result.registration, result.valid);
    metrics["Convergence"] = ConvergenceJson(result.registration.log);
    Json::Value& structures = metrics["Structures"] = Json::Value(Json::arrayValue);
    for (size_t n = 0; ctStructures && n < ctStructures->size() && n < result.structures.size(); n++)
    {
      Json::Value m(Json::objectValue);
      m["Name"] = (*ctStructures)[n].name;
      m["ContoursOnCT"] = static_cast<Json::UInt64>((*ctStructures)[n].contours.size());
      m["ContoursOnCBCT"] = static_cast<Json::UInt64>(result.structures[n].contours.size());
      if (n < result.propagation.size())
      {
        m["ShareOfVolumeInFieldOfView"] = result.propagation[n].ShareKept();
      }
      structures.append(m);
    }
    return metrics;
  }

  Json::Value SimilarityJson(const CaseSimilarity& similarity)
  {
    Json::Value out(Json::objectValue);
    for (const auto& [key, scores] : {std::pair<const char*, SimilarityScores>{"Rigid", similarity.rigid},
                                      {"Deformed", similarity.deformed}})
    {
      out[key]["NMI"] = FiniteOrNull(scores.nmi);
      out[key]["EdgeRMSE"] = FiniteOrNull(scores.edgeRmse);
    }
    return out;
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
