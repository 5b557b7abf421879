#include "OutputMark.h"

namespace disc
{
  std::vector<std::string> OutputUids(const DicomOutputs& outputs)
  {
    std::vector<std::string> uids = {outputs.correctedSeriesUid, outputs.registration.sopInstanceUid};
    if (outputs.structureSet)
    {
      uids.push_back(outputs.structureSet->sopInstanceUid);
    }
    return uids;
  }

  Json::Value OutputMark(const std::string& entryId, const std::string& key, const std::string& cbctSeriesId,
                         const std::string& state)
  {
    Json::Value mark(Json::objectValue);
    mark["Entry"] = entryId;
    mark["Key"] = key;
    mark["CBCT"] = cbctSeriesId;
    mark["State"] = state;
    return mark;
  }
}
