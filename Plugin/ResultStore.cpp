#include "ResultStore.h"

namespace disc
{
  namespace
  {
    // Each try re-reads the revision; a conflict means another writer came in between.
    const int kWriteTries = 10;
  }

  bool IResultStore::GetSeriesMetadata(std::string& value, const std::string& seriesId, int index)
  {
    std::string revision;
    return ReadSeriesMetadata(value, revision, seriesId, index);
  }

  bool IResultStore::SetSeriesMetadata(const std::string& seriesId, int index, const std::string& value)
  {
    for (int attempt = 0; attempt < kWriteTries; attempt++)
    {
      std::string old, revision;
      ReadSeriesMetadata(old, revision, seriesId, index);
      const WriteResult result = WriteSeriesMetadata(seriesId, index, value, revision);
      if (result != WriteResult::Conflict)
      {
        return result == WriteResult::Written;
      }
    }
    return false;
  }

  bool IResultStore::DeleteSeriesMetadata(const std::string& seriesId, int index)
  {
    for (int attempt = 0; attempt < kWriteTries; attempt++)
    {
      std::string old, revision;
      if (!ReadSeriesMetadata(old, revision, seriesId, index))
      {
        return false;
      }
      const WriteResult result = DeleteSeriesMetadataAt(seriesId, index, revision);
      if (result != WriteResult::Conflict)
      {
        return result == WriteResult::Written;
      }
    }
    return false;
  }
}
