#include "SeriesClassifier.h"

#include "InputLimits.h"
#include "ResultStore.h"

#include <algorithm>

namespace disc
{
  const char* const kOwnManufacturer = kDiscManufacturer;

  bool IsCbct(const StoredSeries& series, const CbctRules& rules)
  {
    return !CbctEvidence(series, rules).empty();
  }

  std::string CbctEvidence(const StoredSeries& series, const CbctRules& rules)
  {
    if (series.modality != "CT")
    {
      return std::string();
    }
    const std::pair<const char*, std::pair<const Pattern*, const std::string*>> attributes[] = {
      {"SeriesDescription", {&rules.seriesDescription, &series.seriesDescription}},
      {"Manufacturer", {&rules.manufacturer, &series.manufacturer}},
      {"StationName", {&rules.stationName, &series.stationName}},
      {"ImageType", {&rules.imageType, &series.imageType}}};
    for (const auto& [name, rule] : attributes)
    {
      if (rule.first->Matches(*rule.second))
      {
        return std::string(name) + " \"" + Excerpt(*rule.second) + "\"";
      }
    }
    return std::string();
  }

  namespace
  {
    // What a rename or another system leaves of a DISC output: its mark and its equipment.
    std::string WriterEvidence(const StoredSeries& series)
    {
      if (series.hasOutputMark)
      {
        return "the plugin's output mark in its metadata " + std::to_string(kOutputMarkMetadata);
      }
      const auto& equipment = series.contributingManufacturers;
      if (std::find(equipment.begin(), equipment.end(), kOwnManufacturer) != equipment.end())
      {
        return std::string("Contributing Equipment of manufacturer ") + kOwnManufacturer;
      }
      return std::string();
    }
  }

  std::string DiscOutputEvidence(const StoredSeries& series, const OutputDescriptions& outputs)
  {
    const std::string writer = WriterEvidence(series);
    if (!writer.empty())
    {
      return writer;
    }
    if (series.imageType.find("DERIVED") == std::string::npos)
    {
      return std::string();
    }
    if (series.manufacturer.find(kOwnManufacturer) != std::string::npos)
    {
      return std::string("a derived image of manufacturer ") + kOwnManufacturer;
    }
    if (!outputs.correctedCbct.empty() && series.seriesDescription.rfind(outputs.correctedCbct, 0) == 0)
    {
      return "a derived image described \"" + Excerpt(series.seriesDescription) + "\"";
    }
    return std::string();
  }

  bool IsOwnOutput(const StoredSeries& series, const OutputPredicate& isRecordedOutput)
  {
    if (!WriterEvidence(series).empty())
    {
      return true;
    }
    if (series.manufacturer.find(kOwnManufacturer) != std::string::npos &&
        series.imageType.find("DERIVED") != std::string::npos)
    {
      return true;
    }
    return isRecordedOutput && isRecordedOutput(series);
  }

  const StoredStructureSet* FindStructureSetFor(const StoredSeries& ct,
                                              const std::vector<StoredStructureSet>& structureSets)
  {
    const StoredStructureSet* best = nullptr;
    for (const StoredStructureSet& rt : structureSets)
    {
      const auto& refs = rt.referencedSeriesUids;
      if (std::find(refs.begin(), refs.end(), ct.seriesInstanceUid) != refs.end() &&
          (best == nullptr || rt.dateTime > best->dateTime))
      {
        best = &rt;
      }
    }
    return best;
  }

  PlanningCtChoice ChoosePlanningCt(const StoredSeries& cbct, const std::vector<StoredSeries>& candidates,
                                    const std::vector<StoredStructureSet>& structureSets,
                                    const Configuration& config, const OutputPredicate& isRecordedOutput)
  {
    PlanningCtChoice best;
    bool bestReferenced = false;
    for (const StoredSeries& series : candidates)
    {
      if (series.id == cbct.id || series.patientId != cbct.patientId || series.modality != "CT" ||
          IsCbct(series, config.cbct) || IsOwnOutput(series, isRecordedOutput))
      {
        continue;
      }
      const Pattern& rule = config.planningCt.seriesDescription;
      if (!rule.source.empty() && !rule.Matches(series.seriesDescription))
      {
        continue;
      }

      const StoredStructureSet* rt = FindStructureSetFor(series, structureSets);
      const bool referenced = config.planningCt.preferStructureSetReference && rt != nullptr;
      const bool better = best.ct == nullptr || (referenced && !bestReferenced) ||
                          (referenced == bestReferenced && series.dateTime > best.ct->dateTime);
      if (better)
      {
        best.ct = &series;
        best.structureSet = rt;
        bestReferenced = referenced;
      }
    }
    return best;
  }
}
