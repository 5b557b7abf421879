#pragma once
// An in-memory IResultStore for the unit tests: series with a UID and metadata, added by hand;
// deletions are recorded.
#include "ResultStore.h"

#include <map>
#include <string>
#include <vector>

namespace disc
{
  class FakeResultStore : public IResultStore
  {
  public:
    void AddSeries(const std::string& id, const std::string& uid);
    bool Exists(const std::string& id) const;
    std::string Metadata(const std::string& id, int index) const;  // empty when absent

    bool GetSeriesMetadata(std::string& value, const std::string& seriesId, int index) override;
    bool SetSeriesMetadata(const std::string& seriesId, int index, const std::string& value) override;
    bool DeleteSeriesMetadata(const std::string& seriesId, int index) override;
    bool DeleteSeries(const std::string& seriesId) override;
    std::vector<std::string> FindSeriesByUid(const std::string& seriesInstanceUid) override;
    std::vector<std::string> ListAllSeries() override;

    std::vector<std::string> deleted;

  private:
    struct Series
    {
      std::string uid;
      std::map<int, std::string> metadata;
    };
    std::map<std::string, Series> series_;
  };
}
