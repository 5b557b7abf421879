#pragma once
// How an output of the plugin is known in Orthanc before and after its commit: the UIDs a
// commit journals before uploading, and the mark each output series carries
// (kOutputMarkMetadata): {"Entry", "Key", "CBCT", "State": "pending" | "committed"}.
#include "CaseWriting.h"

#include <json/value.h>

#include <string>
#include <vector>

namespace disc
{
  // The corrected CBCT's SeriesInstanceUID and the SOPInstanceUIDs of the REG and the RTSTRUCT
  // (each alone in a series of its own, the UIDs all made by the writer for this registration).
  std::vector<std::string> OutputUids(const DicomOutputs& outputs);

  Json::Value OutputMark(const std::string& entryId, const std::string& key, const std::string& cbctSeriesId,
                         const std::string& state);
}
