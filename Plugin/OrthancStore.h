#pragma once
// IDicomStore over Orthanc's REST API (series and study summaries, the first instance's tags,
// and the RTSTRUCT's references read by navigating /instances/{id}/content, so that large
// structure sets are never downloaded just to be classified); IResultStore over the same API
// (series metadata by numeric index with its ETag and If-Match, DELETE /series, POST
// /tools/lookup, GET /series).
#include "DicomStore.h"
#include "ResultStore.h"

#include <json/value.h>

namespace disc
{
  class OrthancStore : public IDicomStore, public IResultStore
  {
  public:
    bool LookupSeries(StoredSeries& info, const std::string& seriesId) override;
    bool LookupStructureSet(StoredStructureSet& info, const std::string& instanceId) override;
    std::vector<StoredSeries> ListPatientSeries(const std::string& patientId) override;
    std::vector<StoredStructureSet> ListPatientStructureSets(const std::string& patientId) override;

    bool ReadSeriesMetadata(std::string& value, std::string& revision, const std::string& seriesId,
                            int index) override;
    WriteResult WriteSeriesMetadata(const std::string& seriesId, int index, const std::string& value,
                                    const std::string& revision) override;
    WriteResult DeleteSeriesMetadataAt(const std::string& seriesId, int index, const std::string& revision) override;
    bool DeleteSeries(const std::string& seriesId) override;
    std::vector<std::string> FindSeriesByUid(const std::string& seriesInstanceUid) override;
    std::vector<std::string> ListAllSeries() override;

  private:
    bool FillSeries(StoredSeries& info, const Json::Value& series);
  };
}
