#include "Summary.h"

#include "Exception.h"
#include "JsonValues.h"

#include <json/writer.h>

#include <fstream>

namespace disc
{
  namespace
  {
    template <typename TArray>
    Json::Value Array(const TArray& values)
    {
      Json::Value out(Json::arrayValue);
      for (const auto& v : values)
      {
        out.append(FiniteOrNull(v));
      }
      return out;
    }

    Json::Value RigidToJson(const RegistrationParams& params, const RigidResult& rigid)
    {
      Json::Value out;
      out["enabled"] = params.rigid.enabled;
      out["initialization"] = rigid.initialization;
      Json::Value matrix(Json::arrayValue);
      for (const auto& row : rigid.transform.Homogeneous())
      {
        matrix.append(Array(row));
      }
      out["matrix"] = matrix;
      out["matrixMaps"] = "CBCT LPS point -> CT LPS point (mm)";
      out["translationMm"] = Array(rigid.transform.translation);
      out["rotationDegrees"] = rigid.transform.RotationAngleDegrees();
      out["metric"] = params.rigid.enabled ? FiniteOrNull(rigid.metricValue) : Json::Value(Json::nullValue);
      out["iterationsPerLevel"] = Array(rigid.iterationsPerLevel);
      out["seconds"] = rigid.seconds;
      return out;
    }

    Json::Value DeformableToJson(const RegistrationResult& r)
    {
      Json::Value out;
      out["backend"] = r.backend;
      out["deltaHU"] = FiniteOrNull(r.deltaHU);
      out["hu0"] = FiniteOrNull(r.hu0);
      out["medianA"] = FiniteOrNull(r.medianA);
      out["aMin"] = FiniteOrNull(r.aMin);
      out["aMax"] = FiniteOrNull(r.aMax);
      out["iterationsPerLevel"] = Array(r.iterationsPerLevel);
      out["seconds"] = r.seconds;
      out["secondsBeforeLevels"] = r.secondsBeforeLevels;
      out["secondsPerLevel"] = Array(r.secondsPerLevel);
      Json::Value log(Json::arrayValue);
      for (const auto& record : r.log)
      {
        Json::Value line;
        line["level"] = record.level;
        line["iteration"] = record.iteration;
        line["l"] = FiniteOrNull(record.l);
        line["meanA"] = FiniteOrNull(record.meanA);
        line["meanB"] = FiniteOrNull(record.meanB);
        line["maskedFraction"] = FiniteOrNull(record.maskedFraction);
        line["fillPasses"] = record.fillPasses;
        line["seconds"] = record.seconds;
        log.append(line);
      }
      out["log"] = log;
      return out;
    }
  }

  Json::Value GeometryToJson(const Geometry& g)
  {
    Json::Value out;
    out["size"] = Array(g.size);
    out["spacing"] = Array(g.spacing);
    out["origin"] = Array(g.origin);
    Json::Value direction(Json::arrayValue);
    for (const auto& row : g.direction)
    {
      direction.append(Array(row));
    }
    out["direction"] = direction;
    return out;
  }

  Json::Value MakeSummary(const CommandLine& line, const Geometry& ct, const Geometry& cbct,
                          const CaseResult& result, const Timings& timings,
                          const std::map<std::string, std::string>& outputs)
  {
    Json::Value out;
    out["tool"] = "disc-register";
    out["inputs"]["ct"] = line.ct;
    out["inputs"]["cbct"] = line.cbct;
    out["inputs"]["ctGeometry"] = GeometryToJson(ct);
    out["inputs"]["cbctGeometry"] = GeometryToJson(cbct);
    out["parameters"] = ParametersToJson(line.params);
    out["rigid"] = RigidToJson(line.params, result.rigid);
    if (result.softTissue.points)
    {
      out["rigid"]["softTissueMatch"]["delivered"] = FiniteOrNull(result.softTissue.delivered);
      out["rigid"]["softTissueMatch"]["rigid"] = FiniteOrNull(result.softTissue.rigid);
      out["rigid"]["softTissueMatch"]["points"] = static_cast<Json::UInt64>(result.softTissue.points);
    }
    out["deformable"] = DeformableToJson(result.registration);
    size_t valid = 0;
    for (uint8_t v : result.valid.voxels)
    {
      valid += v;
    }
    out["validVoxels"] = static_cast<Json::UInt64>(valid);
    out["stages"] = Json::Value(Json::arrayValue);
    for (const auto& [name, seconds] : timings)
    {
      Json::Value stage;
      stage["stage"] = name;
      stage["seconds"] = seconds;
      out["stages"].append(stage);
      out["seconds"][name] = seconds;
    }
    for (const auto& [name, file] : outputs)
    {
      out["outputs"][name] = file;
    }
    out["fieldConvention"] =
      "pull: at CBCT voxel x, v(x) in LPS mm; x + v(x) is the corresponding point of the original CT";
    return out;
  }

  void WriteJson(const Json::Value& value, const std::string& path)
  {
    Json::StreamWriterBuilder builder;
    builder["indentation"] = "  ";
    std::ofstream file(path);
    file << Json::writeString(builder, value) << "\n";
    if (!file)
    {
      throw Exception(ErrorKind::BadInput, path + ": cannot be written");
    }
  }
}
