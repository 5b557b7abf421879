#include "ResultRegistry.h"

#include "AutomationEvents.h"

#include <json/reader.h>
#include <json/writer.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <random>

namespace disc
{
  namespace
  {
    const char* const kOutputSeriesKeys[] = {"CorrectedCBCT", "RegistrationSeries", "RTSTRUCTSeries"};
    const int kIndexVersion = 2;

    const EntryState kStates[] = {EntryState::Queued,    EntryState::Committing, EntryState::Committed,
                                  EntryState::Failed,    EntryState::Cancelled,  EntryState::Superseded};

    bool ParseState(EntryState& state, const std::string& text)
    {
      for (EntryState s : kStates)
      {
        if (text == ToString(s))
        {
          state = s;
          return true;
        }
      }
      return false;
    }

    bool Has(const Json::Value& record, const char* key, const std::string& value)
    {
      return record.isMember(key) && record[key].isString() && record[key].asString() == value;
    }

    bool IsVisible(const RegistrationEntry& entry)
    {
      return entry.state == EntryState::Committed || entry.state == EntryState::Superseded;
    }

    bool HasOutput(const RegistrationEntry& entry, const std::string& seriesId)
    {
      for (const char* key : kOutputSeriesKeys)
      {
        if (Has(entry.record, key, seriesId))
        {
          return true;
        }
      }
      return false;
    }

    std::string Compact(const Json::Value& value)
    {
      Json::StreamWriterBuilder builder;
      builder["indentation"] = "";
      return Json::writeString(builder, value);
    }

    bool Parse(Json::Value& value, const std::string& text)
    {
      Json::CharReaderBuilder builder;
      std::unique_ptr<Json::CharReader> reader(builder.newCharReader());
      std::string errors;
      return reader->parse(text.data(), text.data() + text.size(), &value, &errors);
    }

    std::string NewEntryId(uint64_t sequence)
    {
      static std::mt19937_64 random{std::random_device{}()};
      char text[40];
      std::snprintf(text, sizeof(text), "%016llx-%08x", static_cast<unsigned long long>(sequence),
                    static_cast<unsigned>(random() & 0xffffffffu));
      return text;
    }
  }

  const char* ToString(EntryState state)
  {
    switch (state)
    {
      case EntryState::Queued:
        return "queued";
      case EntryState::Committing:
        return "committing";
      case EntryState::Committed:
        return "committed";
      case EntryState::Failed:
        return "failed";
      case EntryState::Cancelled:
        return "cancelled";
      default:
        return "superseded";
    }
  }

  Json::Value EntryToJson(const RegistrationEntry& entry)
  {
    Json::Value json(Json::objectValue);
    json["Entry"] = entry.id;
    json["Key"] = entry.key.text;
    json["Base"] = entry.key.base;
    json["CT"] = entry.ct;
    json["CBCT"] = entry.cbct;
    json["Patient"] = entry.patient;
    json["PatientID"] = entry.patientId;
    json["State"] = ToString(entry.state);
    json["Sequence"] = static_cast<Json::UInt64>(entry.sequence);
    json["Job"] = entry.jobId;
    json["Time"] = entry.time;
    json["Request"] = entry.request;
    json["OutputUIDs"] = Json::Value(Json::arrayValue);
    for (const std::string& uid : entry.outputUids)
    {
      json["OutputUIDs"].append(uid);
    }
    json["Record"] = entry.record;
    json["Error"] = entry.error;
    json["SupersededBy"] = entry.supersededBy;
    return json;
  }

  bool EntryFromJson(RegistrationEntry& entry, const Json::Value& json)
  {
    if (!json.isObject() || !json["Entry"].isString() || !json["Key"].isString() || !json["Base"].isString() ||
        !json["CT"].isString() || !json["CBCT"].isString() || !json["State"].isString() ||
        !json["Sequence"].isUInt64() || !ParseState(entry.state, json["State"].asString()))
    {
      return false;
    }
    entry.id = json["Entry"].asString();
    entry.key.text = json["Key"].asString();
    entry.key.base = json["Base"].asString();
    entry.ct = json["CT"].asString();
    entry.cbct = json["CBCT"].asString();
    entry.patient = json["Patient"].asString();
    entry.patientId = json["PatientID"].asString();
    entry.sequence = json["Sequence"].asUInt64();
    entry.jobId = json["Job"].asString();
    entry.time = json["Time"].asString();
    entry.request = json["Request"];
    entry.outputUids.clear();
    for (const Json::Value& uid : json["OutputUIDs"])
    {
      entry.outputUids.push_back(uid.asString());
    }
    entry.record = json["Record"];
    entry.error = json["Error"].asString();
    entry.supersededBy = json["SupersededBy"].asString();
    return true;
  }

  ResultRegistry::ResultRegistry(IResultStore* store, IndexSaver saveIndex) :
    store_(store),
    saveIndex_(std::move(saveIndex))
  {
  }

  bool ResultRegistry::Load(const std::string& index)
  {
    Json::Value parsed;
    const bool ok = Parse(parsed, index) && parsed.isObject() && parsed["Version"] == kIndexVersion &&
                    parsed["CBCTs"].isArray();
    std::lock_guard<std::mutex> lock(mutex_);
    byCbct_.clear();
    if (!ok)
    {
      return false;
    }
    for (const Json::Value& id : parsed["CBCTs"])
    {
      std::string text;
      Json::Value entries;
      if (store_ == nullptr || !id.isString() || !store_->GetSeriesMetadata(text, id.asString(), kCbctRegistrationsMetadata) ||
          !Parse(entries, text) || !entries.isArray())
      {
        indexUnsaved_ = true;  // the CBCT went while the plugin was not listening
        continue;
      }
      for (const Json::Value& json : entries)
      {
        RegistrationEntry entry;
        if (EntryFromJson(entry, json) && entry.cbct == id.asString())
        {
          lastSequence_ = std::max(lastSequence_, entry.sequence);
          byCbct_[entry.cbct].push_back(std::move(entry));
        }
      }
    }
    if (indexUnsaved_)
    {
      SaveIndexLocked();
    }
    return true;
  }

  ResultRegistry::Claim ResultRegistry::ClaimRegistration(const ClaimRequest& request)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<RegistrationEntry>& entries = byCbct_[request.cbct];
    const RegistrationEntry* newest = nullptr;
    for (const RegistrationEntry& entry : entries)
    {
      if (entry.key == request.key && (newest == nullptr || entry.sequence > newest->sequence))
      {
        newest = &entry;
      }
    }
    if (newest != nullptr && !request.force)
    {
      const bool answers = newest->IsLive() || newest->state == EntryState::Committed ||
                           (request.automatic && (newest->state == EntryState::Failed ||
                                                  newest->state == EntryState::Cancelled));
      if (answers)
      {
        return Claim{false, *newest};
      }
    }

    const uint64_t now = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                 std::chrono::system_clock::now().time_since_epoch()).count());
    lastSequence_ = std::max(lastSequence_ + 1, now);
    RegistrationEntry entry;
    entry.sequence = lastSequence_;
    entry.id = NewEntryId(entry.sequence);
    entry.key = request.key;
    entry.ct = request.ct;
    entry.cbct = request.cbct;
    entry.patient = request.patient;
    entry.patientId = request.patientId;
    entry.request = request.request;
    entry.time = UtcTimestamp();
    const bool firstOfCbct = entries.empty();
    entries.push_back(entry);
    SaveLocked(request.cbct);
    if (firstOfCbct)
    {
      SaveIndexLocked();
    }
    return Claim{true, entry};
  }

  RegistrationEntry* ResultRegistry::FindLocked(const std::string& entryId)
  {
    for (auto& [cbct, entries] : byCbct_)
    {
      for (RegistrationEntry& entry : entries)
      {
        if (entry.id == entryId)
        {
          return &entry;
        }
      }
    }
    return nullptr;
  }

  void ResultRegistry::SetJob(const std::string& entryId, const std::string& jobId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (RegistrationEntry* entry = FindLocked(entryId))
    {
      entry->jobId = jobId;
      SaveLocked(entry->cbct);
    }
  }

  bool ResultRegistry::BeginCommit(const std::string& entryId, const std::vector<std::string>& outputUids)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    RegistrationEntry* entry = FindLocked(entryId);
    if (entry == nullptr || !entry->IsLive())
    {
      return false;
    }
    entry->state = EntryState::Committing;
    entry->outputUids = outputUids;
    entry->time = UtcTimestamp();
    const std::string cbct = entry->cbct;
    SaveLocked(cbct);
    return FindLocked(entryId) != nullptr;  // the save drops the entries of a deleted CBCT
  }

  bool ResultRegistry::Commit(const std::string& entryId, const Json::Value& record)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    RegistrationEntry* entry = FindLocked(entryId);
    if (entry == nullptr || entry->state != EntryState::Committing)
    {
      return false;
    }
    entry->state = EntryState::Committed;
    entry->record = record;
    entry->outputUids.clear();  // the record names the outputs now
    entry->time = UtcTimestamp();
    SupersedeLocked(*entry);
    const std::string cbct = entry->cbct;
    SaveLocked(cbct);
    return FindLocked(entryId) != nullptr;
  }

  void ResultRegistry::SupersedeLocked(RegistrationEntry& committed)
  {
    for (RegistrationEntry& other : byCbct_[committed.cbct])
    {
      if (&other == &committed || other.key.base != committed.key.base || !IsVisible(other))
      {
        continue;
      }
      // The newer claim wins, whichever job finished first.
      RegistrationEntry& older = other.sequence < committed.sequence ? other : committed;
      const RegistrationEntry& newer = &older == &other ? committed : other;
      older.state = EntryState::Superseded;
      older.supersededBy = newer.id;
    }
  }

  void ResultRegistry::Fail(const std::string& entryId, const std::string& error)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (RegistrationEntry* entry = FindLocked(entryId))
    {
      entry->state = EntryState::Failed;
      entry->error = error;
      entry->outputUids.clear();
      entry->time = UtcTimestamp();
      SaveLocked(entry->cbct);
    }
  }

  void ResultRegistry::Cancel(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (RegistrationEntry* entry = FindLocked(entryId))
    {
      entry->state = EntryState::Cancelled;
      entry->outputUids.clear();
      entry->time = UtcTimestamp();
      SaveLocked(entry->cbct);
    }
  }

  void ResultRegistry::Requeue(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (RegistrationEntry* entry = FindLocked(entryId))
    {
      entry->state = EntryState::Queued;
      entry->outputUids.clear();
      entry->time = UtcTimestamp();
      SaveLocked(entry->cbct);
    }
  }

  void ResultRegistry::Remove(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [cbct, entries] : byCbct_)
    {
      const auto found = std::find_if(entries.begin(), entries.end(),
                                      [&](const RegistrationEntry& e) { return e.id == entryId; });
      if (found != entries.end())
      {
        entries.erase(found);
        const std::string id = cbct;
        SaveLocked(id);
        return;
      }
    }
  }

  std::optional<RegistrationEntry> ResultRegistry::Find(const std::string& entryId) const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    RegistrationEntry* entry = const_cast<ResultRegistry*>(this)->FindLocked(entryId);
    return entry == nullptr ? std::nullopt : std::optional<RegistrationEntry>(*entry);
  }

  std::vector<RegistrationEntry> ResultRegistry::Live() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<RegistrationEntry> live;
    for (const auto& [cbct, entries] : byCbct_)
    {
      std::copy_if(entries.begin(), entries.end(), std::back_inserter(live),
                   [](const RegistrationEntry& e) { return e.IsLive(); });
    }
    return live;
  }

  std::vector<RegistrationEntry> ResultRegistry::Visible() const
  {
    std::vector<RegistrationEntry> visible;
    std::lock_guard<std::mutex> lock(mutex_);
    ForEachVisibleLocked([&](const RegistrationEntry& e) { visible.push_back(e); });
    return visible;
  }

  bool ResultRegistry::HasEntries(const std::string& cbctSeriesId) const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto found = byCbct_.find(cbctSeriesId);
    return found != byCbct_.end() && !found->second.empty();
  }

  bool ResultRegistry::OnSeriesDeleted(const std::string& seriesId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (byCbct_.erase(seriesId) != 0)
    {
      unsaved_.erase(seriesId);  // its metadata went with it
      indexUnsaved_ = true;
      return true;
    }
    bool changed = false;
    for (auto& [cbct, entries] : byCbct_)
    {
      const size_t before = entries.size();
      entries.erase(std::remove_if(entries.begin(), entries.end(),
                                   [&](const RegistrationEntry& e) { return IsVisible(e) && HasOutput(e, seriesId); }),
                    entries.end());
      if (entries.size() != before)
      {
        unsaved_.insert(cbct);
        changed = true;
      }
    }
    return changed;
  }

  void ResultRegistry::SaveChanges()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::set<std::string> cbcts = std::move(unsaved_);
    unsaved_.clear();
    for (const std::string& cbct : cbcts)
    {
      SaveLocked(cbct);
    }
    if (indexUnsaved_)
    {
      SaveIndexLocked();
    }
  }

  void ResultRegistry::SaveLocked(const std::string& cbctSeriesId)
  {
    auto found = byCbct_.find(cbctSeriesId);
    if (store_ == nullptr || found == byCbct_.end())
    {
      return;
    }
    bool exists;
    if (found->second.empty())
    {
      store_->DeleteSeriesMetadata(cbctSeriesId, kCbctRegistrationsMetadata);
      exists = false;
    }
    else
    {
      Json::Value array(Json::arrayValue);
      for (const RegistrationEntry& entry : found->second)
      {
        array.append(EntryToJson(entry));
      }
      exists = store_->SetSeriesMetadata(cbctSeriesId, kCbctRegistrationsMetadata, Compact(array));
    }
    if (!exists)
    {
      byCbct_.erase(found);  // no entries, or the CBCT is gone
      SaveIndexLocked();
    }
  }

  void ResultRegistry::SaveIndexLocked()
  {
    indexUnsaved_ = false;
    if (!saveIndex_)
    {
      return;
    }
    Json::Value index(Json::objectValue);
    index["Version"] = kIndexVersion;
    index["CBCTs"] = Json::Value(Json::arrayValue);
    for (const auto& [cbct, entries] : byCbct_)
    {
      if (!entries.empty())
      {
        index["CBCTs"].append(cbct);
      }
    }
    saveIndex_(Compact(index));
  }

  template <typename Visit>
  void ResultRegistry::ForEachVisibleLocked(Visit visit) const
  {
    std::vector<const RegistrationEntry*> visible;
    for (const auto& [cbct, entries] : byCbct_)
    {
      for (const RegistrationEntry& entry : entries)
      {
        if (IsVisible(entry))
        {
          visible.push_back(&entry);
        }
      }
    }
    // Newest first: by the time of the record, then by claim order.
    std::sort(visible.begin(), visible.end(), [](const RegistrationEntry* a, const RegistrationEntry* b) {
      const std::string ta = a->record["Time"].asString();
      const std::string tb = b->record["Time"].asString();
      return ta != tb ? ta > tb : a->sequence > b->sequence;
    });
    for (const RegistrationEntry* entry : visible)
    {
      visit(*entry);
    }
  }

  namespace
  {
    Json::Value Listed(const RegistrationEntry& entry)
    {
      Json::Value record = entry.record;
      record["Entry"] = entry.id;
      record["Key"] = entry.key.text;
      record["State"] = ToString(entry.state);
      record["Superseded"] = entry.state == EntryState::Superseded;
      if (!entry.supersededBy.empty())
      {
        record["SupersededBy"] = entry.supersededBy;
      }
      return record;
    }
  }

  Json::Value ResultRegistry::List(const std::string& patientId, const std::string& cbctSeriesId) const
  {
    Json::Value answer(Json::arrayValue);
    std::lock_guard<std::mutex> lock(mutex_);
    ForEachVisibleLocked([&](const RegistrationEntry& e) {
      if ((patientId.empty() || e.patient == patientId || e.patientId == patientId) &&
          (cbctSeriesId.empty() || e.cbct == cbctSeriesId))
      {
        answer.append(Listed(e));
      }
    });
    return answer;
  }

  Json::Value ResultRegistry::ForSeries(const std::string& seriesId) const
  {
    Json::Value answer(Json::arrayValue);
    std::lock_guard<std::mutex> lock(mutex_);
    ForEachVisibleLocked([&](const RegistrationEntry& e) {
      if (e.ct == seriesId || e.cbct == seriesId || HasOutput(e, seriesId))
      {
        answer.append(Listed(e));
      }
    });
    return answer;
  }

  bool ResultRegistry::IsOutput(const StoredSeries& series) const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [cbct, entries] : byCbct_)
    {
      for (const RegistrationEntry& entry : entries)
      {
        if ((IsVisible(entry) && HasOutput(entry, series.id)) ||
            std::find(entry.outputUids.begin(), entry.outputUids.end(), series.seriesInstanceUid) !=
              entry.outputUids.end())
        {
          return true;
        }
      }
    }
    return false;
  }

  size_t ResultRegistry::Size() const
  {
    size_t count = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    ForEachVisibleLocked([&](const RegistrationEntry&) { count++; });
    return count;
  }
}
