#include "StartupRecovery.h"

#include <json/reader.h>
#include <json/writer.h>

#include <algorithm>
#include <memory>
#include <set>

namespace disc
{
  namespace
  {
    // The mark of a series, or null when it has none (or not one of ours).
    Json::Value ReadMark(IResultStore& store, const std::string& seriesId)
    {
      std::string text;
      if (!store.GetSeriesMetadata(text, seriesId, kOutputMarkMetadata))
      {
        return Json::Value();
      }
      Json::CharReaderBuilder builder;
      std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
      Json::Value mark;
      std::string errors;
      return reader->parse(text.data(), text.data() + text.size(), &mark, &errors) && mark.isObject() &&
                 mark["Entry"].isString() && mark["State"].isString()
               ? mark : Json::Value();
    }

    bool Names(const RegistrationEntry& entry, const std::string& seriesId)
    {
      for (const char* key : {"CorrectedCBCT", "RegistrationSeries", "RTSTRUCTSeries"})
      {
        if (entry.record[key].isString() && entry.record[key].asString() == seriesId)
        {
          return true;
        }
      }
      return false;
    }
  }

  std::vector<std::string> RemoveJournaledOutputs(const RegistrationEntry& entry, IResultStore& store)
  {
    std::vector<std::string> removed;
    for (const std::string& uid : entry.outputUids)
    {
      for (const std::string& seriesId : store.FindSeriesByUid(uid))
      {
        const Json::Value mark = ReadMark(store, seriesId);
        if ((mark.isNull() || mark["Entry"].asString() == entry.id) && store.DeleteSeries(seriesId))
        {
          removed.push_back(seriesId);
        }
      }
    }
    return removed;
  }

  RecoveryReport RecoverAtStartup(ResultRegistry& registry, IResultStore& store, const std::vector<std::string>* scan)
  {
    RecoveryReport report;
    std::set<std::string> deleted;
    auto remove = [&](const std::string& seriesId) {
      if (deleted.insert(seriesId).second && store.DeleteSeries(seriesId))
      {
        report.deletedSeries.push_back(seriesId);
      }
    };

    // 1. The journals of this node's interrupted jobs.
    for (const RegistrationEntry& entry : registry.OwnLive())
    {
      for (const std::string& seriesId : RemoveJournaledOutputs(entry, store))
      {
        deleted.insert(seriesId);
        report.deletedSeries.push_back(seriesId);
      }
      registry.Requeue(entry.id);
      if (const std::optional<RegistrationEntry> requeued = registry.Find(entry.id))
      {
        report.toResubmit.push_back(*requeued);
      }
    }

    // 2. Pending marks; 4. candidates (their entries may have been written by another node).
    const std::vector<std::string> all = store.ListAllSeries();
    const std::set<std::string> existing(all.begin(), all.end());
    for (const std::string& seriesId : scan != nullptr ? *scan : all)
    {
      if (deleted.count(seriesId) != 0 || existing.count(seriesId) == 0)
      {
        continue;
      }
      Json::Value mark = ReadMark(store, seriesId);
      if (mark.isNull())
      {
        if (!registry.HasEntries(seriesId) && !registry.Refresh(seriesId))
        {
          report.unregistered.push_back(seriesId);
        }
        continue;
      }
      if (mark["State"].asString() == "committed")
      {
        continue;
      }
      const std::optional<RegistrationEntry> entry = registry.Find(mark["Entry"].asString());
      if (entry && (entry->state == EntryState::Committed || entry->state == EntryState::Superseded) &&
          Names(*entry, seriesId))
      {
        mark["State"] = "committed";
        Json::StreamWriterBuilder builder;
        builder["indentation"] = "";
        store.SetSeriesMetadata(seriesId, kOutputMarkMetadata, Json::writeString(builder, mark));
        report.completedMarks.push_back(seriesId);
      }
      else
      {
        remove(seriesId);
      }
    }

    // 3. Outputs deleted while the plugin was not listening.
    for (const RegistrationEntry& entry : registry.Visible())
    {
      for (const char* key : {"CorrectedCBCT", "RegistrationSeries", "RTSTRUCTSeries"})
      {
        const Json::Value& id = entry.record[key];
        if (id.isString() && existing.count(id.asString()) == 0 && registry.OnSeriesDeleted(id.asString()))
        {
          report.forgottenRegistrations++;
          break;
        }
      }
    }
    registry.SaveChanges();
    return report;
  }
}
