#pragma once
// summary.json of a disc-register run: inputs, parameters, the rigid result, the deformable
// result with its per-iteration convergence log, timings and the files written.
#include "CommandLine.h"
#include "RegisterCase.h"
#include "ParamsJson.h"

#include <json/value.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace disc
{
  using Timings = std::vector<std::pair<std::string, double>>;  // stage name, seconds, in run order

  Json::Value GeometryToJson(const Geometry& geometry);

  Json::Value MakeSummary(const CommandLine& line, const Geometry& ct, const Geometry& cbct,
                          const CaseResult& result, const Timings& timings,
                          const std::map<std::string, std::string>& outputs);

  // Throws disc::Exception(BadInput) when the file cannot be written.
  void WriteJson(const Json::Value& value, const std::string& path);
}
