#pragma once
// An in-memory IResultStore for the unit tests: series with a UID and metadata, added by hand;
// deletions are recorded. Metadata carry revisions as Orthanc's do (a write naming an old
// revision conflicts; an absent value is created whatever revision is named, unless the write
// asks for "only if absent"), and `beforeWrite` lets a test slip another node's write in between
// a read and the write that follows it.
#include "ResultStore.h"

#include <functional>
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

    bool ReadSeriesMetadata(std::string& value, std::string& revision, const std::string& seriesId,
                            int index) override;
    WriteResult WriteSeriesMetadata(const std::string& seriesId, int index, const std::string& value,
                                    const std::string& revision) override;
    WriteResult DeleteSeriesMetadataAt(const std::string& seriesId, int index, const std::string& revision) override;
    bool DeleteSeries(const std::string& seriesId) override;
    std::vector<std::string> FindSeriesByUid(const std::string& seriesInstanceUid) override;
    std::vector<std::string> ListAllSeries() override;

    std::vector<std::string> deleted;
    std::function<void()> beforeWrite;  // called (and cleared) before the next write
    int conflicts = 0;

  private:
    struct Value
    {
      std::string text;
      int revision = 0;
    };
    struct Series
    {
      std::string uid;
      std::map<int, Value> metadata;
    };
    void BeforeWrite();

    std::map<std::string, Series> series_;
  };
}
