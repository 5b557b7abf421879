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
    return value == series->second.metadata.end() ? "" : value->second;
  }

  bool FakeResultStore::GetSeriesMetadata(std::string& value, const std::string& seriesId, int index)
  {
    const auto series = series_.find(seriesId);
    if (series == series_.end() || series->second.metadata.count(index) == 0)
    {
      return false;
    }
    value = series->second.metadata[index];
    return true;
  }

  bool FakeResultStore::SetSeriesMetadata(const std::string& seriesId, int index, const std::string& value)
  {
    const auto series = series_.find(seriesId);
    if (series == series_.end())
    {
      return false;
    }
    series->second.metadata[index] = value;
    return true;
  }

  bool FakeResultStore::DeleteSeriesMetadata(const std::string& seriesId, int index)
  {
    const auto series = series_.find(seriesId);
    return series != series_.end() && series->second.metadata.erase(index) != 0;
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
