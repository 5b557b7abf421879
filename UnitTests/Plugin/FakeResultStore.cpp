#include "FakeResultStore.h"

namespace disc
{
  void FakeResultStore::AddSeries(const std::string& id, const std::string& uid)
  {
    series_[id].uid = uid;
  }

  bool FakeResultStore::Exists(const std::string& id) const
  {
    return series_.count(id) != 0;
  }

  std::string FakeResultStore::Metadata(const std::string& id, int index) const
  {
    const auto series = series_.find(id);
    if (series == series_.end())
    {
      return "";
    }
    const auto value = series->second.metadata.find(index);
    return value == series->second.metadata.end() ? "" : value->second.text;
  }

  void FakeResultStore::BeforeWrite()
  {
    if (beforeWrite)
    {
      const std::function<void()> write = std::move(beforeWrite);
      beforeWrite = nullptr;
      write();
    }
  }

  bool FakeResultStore::ReadSeriesMetadata(std::string& value, std::string& revision, const std::string& seriesId,
                                           int index)
  {
    const auto series = series_.find(seriesId);
    if (series == series_.end() || series->second.metadata.count(index) == 0)
    {
      return false;
    }
    value = series->second.metadata[index].text;
    revision = std::to_string(series->second.metadata[index].revision);
    return true;
  }

  WriteResult FakeResultStore::WriteSeriesMetadata(const std::string& seriesId, int index, const std::string& value,
                                                   const std::string& revision)
  {
    BeforeWrite();
    const auto series = series_.find(seriesId);
    if (series == series_.end())
    {
      return WriteResult::Gone;
    }
    const auto found = series->second.metadata.find(index);
    if (found == series->second.metadata.end())
    {
      series->second.metadata[index] = Value{value, 0};
      return WriteResult::Written;
    }
    if (revision.empty() || revision != std::to_string(found->second.revision))
    {
      conflicts++;
      return WriteResult::Conflict;
    }
    found->second = Value{value, found->second.revision + 1};
    return WriteResult::Written;
  }

  WriteResult FakeResultStore::DeleteSeriesMetadataAt(const std::string& seriesId, int index, const std::string& revision)
  {
    BeforeWrite();
    const auto series = series_.find(seriesId);
    if (series == series_.end() || series->second.metadata.count(index) == 0)
    {
      return WriteResult::Gone;
    }
    if (revision != std::to_string(series->second.metadata[index].revision))
    {
      conflicts++;
      return WriteResult::Conflict;
    }
    series->second.metadata.erase(index);
    return WriteResult::Written;
  }

  bool FakeResultStore::DeleteSeries(const std::string& seriesId)
  {
    if (series_.erase(seriesId) == 0)
    {
      return false;
    }
    deleted.push_back(seriesId);
    return true;
  }

  std::vector<std::string> FakeResultStore::FindSeriesByUid(const std::string& uid)
  {
    std::vector<std::string> found;
    for (const auto& [id, series] : series_)
    {
      if (series.uid == uid)
      {
        found.push_back(id);
      }
    }
    return found;
  }

  std::vector<std::string> FakeResultStore::ListAllSeries()
  {
    std::vector<std::string> ids;
    for (const auto& [id, series] : series_)
    {
      ids.push_back(id);
    }
    return ids;
  }
}
