#pragma once
// The rules of the configuration applied to series: is this a CBCT, is it one of our own
// outputs, and which series of the patient is the planning CT of a CBCT.
#include "Configuration.h"
#include "DicomStore.h"

#include <functional>
#include <string>
#include <vector>

namespace disc
{
  // The Manufacturer of every object the plugin writes (disc_dicom's default).
  extern const char* const kOwnManufacturer;

  // True for a CT-modality series that one of the CBCT rules matches.
  bool IsCbct(const StoredSeries& series, const CbctRules& rules);

  // Which CBCT rule matches a CT-modality series, for messages: "SeriesDescription \"CBCT 1\"";
  // empty when none does (IsCbct is false).
  std::string CbctEvidence(const StoredSeries& series, const CbctRules& rules);

  // Why the series is a DISC output by its own attributes (so that it holds after a restart,
  // a rename and for outputs of another DISC server): the plugin's output mark in its metadata,
  // our manufacturer in its Contributing Equipment or on a derived image, or a derived image
  // described with the corrected CBCT's prefix; empty when it is not one.
  std::string DiscOutputEvidence(const StoredSeries& series, const OutputDescriptions& outputs);

  // Our own outputs: `isRecordedOutput` knows the series the plugin uploaded; the output mark,
  // our Contributing Equipment or a DERIVED series with our manufacturer catch outputs the
  // registry does not know (pending, renamed, an older database, another DISC server).
  using OutputPredicate = std::function<bool(const StoredSeries&)>;
  bool IsOwnOutput(const StoredSeries& series, const OutputPredicate& isRecordedOutput);

  struct PlanningCtChoice
  {
    const StoredSeries* ct = nullptr;                  // null: none qualifies
    const StoredStructureSet* structureSet = nullptr;  // the newest RTSTRUCT referencing it, if any
  };

  // Among `candidates` (series of the CBCT's patient): CT modality, not a CBCT, not our own
  // output, matching the planning-CT description rule, not the CBCT itself. Prefers (when the
  // rule says so) the newest CT referenced by one of `structureSets`, else the newest CT.
  PlanningCtChoice ChoosePlanningCt(const StoredSeries& cbct, const std::vector<StoredSeries>& candidates,
                                    const std::vector<StoredStructureSet>& structureSets,
                                    const Configuration& config, const OutputPredicate& isRecordedOutput);

  // The newest RTSTRUCT among `structureSets` that references the CT, or null.
  const StoredStructureSet* FindStructureSetFor(const StoredSeries& ct,
                                              const std::vector<StoredStructureSet>& structureSets);
}
