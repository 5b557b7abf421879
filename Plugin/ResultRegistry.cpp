#include "ResultRegistry.h"

#include "AutomationEvents.h"
#include "Exception.h"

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
    const int kIndexVersion = 3;  // 2: a single node's, without "Last"
    const int kUpdateTries = 20;     // compare-and-swap attempts before giving up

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
    json["Node"] = entry.node;
    json["LeaseUntil"] = static_cast<Json::Int64>(entry.leaseUntil);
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
    entry.node = json["Node"].asString();
    entry.leaseUntil = json["LeaseUntil"].isInt64() ? json["LeaseUntil"].asInt64() : 0;
    return true;
  }

  ResultRegistry::ResultRegistry(IResultStore* store, IndexSaver saveIndex) :
    store_(store),
    saveIndex_(std::move(saveIndex))
  {
  }

  void ResultRegistry::Configure(const ClaimSettings& settings, Clock clock)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    settings_ = settings;
    clock_ = std::move(clock);
  }

  int64_t ResultRegistry::Now() const
  {
    if (clock_)
    {
      return clock_();
    }
    return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  }

  bool ResultRegistry::Load(const std::string& index)
  {
    Json::Value parsed;
    const bool ok = Parse(parsed, index) && parsed.isObject() &&
                    (parsed["Version"] == kIndexVersion || parsed["Version"] == 2) && parsed["CBCTs"].isArray();
    std::lock_guard<std::mutex> lock(mutex_);
    byCbct_.clear();
    if (!ok)
    {
      return false;
    }
    lastChange_ = parsed["Last"].isInt64() ? parsed["Last"].asInt64() : 0;
    for (const Json::Value& id : parsed["CBCTs"])
    {
      Entries entries;
      std::string revision;
      if (!id.isString() || !ReadLocked(entries, revision, id.asString()))
      {
        indexUnsaved_ = true;  // the CBCT went while the plugin was not listening
        continue;
      }
      CacheLocked(id.asString(), std::move(entries));
    }
    if (indexUnsaved_)
    {
      SaveIndexLocked();
    }
    return true;
  }

  int64_t ResultRegistry::LastChange() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return lastChange_;
  }

  void ResultRegistry::SetLastChange(int64_t sequence)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (sequence != lastChange_ || indexUnsaved_)
    {
      lastChange_ = sequence;
      SaveIndexLocked();
    }
  }

  bool ResultRegistry::Refresh(const std::string& seriesId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Entries entries;
    std::string revision;
    ReadLocked(entries, revision, seriesId);
    const bool has = !entries.empty();
    CacheLocked(seriesId, std::move(entries));
    return has;
  }

  bool ResultRegistry::ReadLocked(Entries& entries, std::string& revision, const std::string& cbctSeriesId)
  {
    entries.clear();
    revision.clear();
    if (store_ == nullptr)
    {
      const auto found = byCbct_.find(cbctSeriesId);
      if (found != byCbct_.end())
      {
        entries = found->second;
      }
      return true;
    }
    std::string text;
    Json::Value array;
    if (!store_->ReadSeriesMetadata(text, revision, cbctSeriesId, kCbctRegistrationsMetadata))
    {
      return false;
    }
    if (Parse(array, text) && array.isArray())
    {
      for (const Json::Value& json : array)
      {
        RegistrationEntry entry;
        if (EntryFromJson(entry, json) && entry.cbct == cbctSeriesId)
        {
          entries.push_back(std::move(entry));
        }
      }
    }
    return true;
  }

  void ResultRegistry::CacheLocked(const std::string& cbctSeriesId, Entries entries)
  {
    // The index is saved with the next SetLastChange or SaveChanges: until then the change log
    // (this write's UpdatedMetadata) finds the CBCT after a crash.
    const bool known = byCbct_.count(cbctSeriesId) != 0;
    if (entries.empty())
    {
      indexUnsaved_ = indexUnsaved_ || known;
      byCbct_.erase(cbctSeriesId);
      return;
    }
    for (const RegistrationEntry& entry : entries)
    {
      lastSequence_ = std::max(lastSequence_, entry.sequence);
    }
    byCbct_[cbctSeriesId] = std::move(entries);
    indexUnsaved_ = indexUnsaved_ || !known;
  }

  ResultRegistry::Updated ResultRegistry::UpdateLocked(const std::string& cbctSeriesId,
                                                       const std::function<bool(Entries&)>& change)
  {
    for (int attempt = 0; attempt < kUpdateTries; attempt++)
    {
      Entries entries;
      std::string revision;
      ReadLocked(entries, revision, cbctSeriesId);
      const bool existed = !revision.empty();
      if (!change(entries))
      {
        CacheLocked(cbctSeriesId, entries);  // what the store holds now
        return Updated::Unchanged;
      }
      WriteResult result = WriteResult::Written;
      if (store_ != nullptr)
      {
        if (!entries.empty())
        {
          Json::Value array(Json::arrayValue);
          for (const RegistrationEntry& entry : entries)
          {
            array.append(EntryToJson(entry));
          }
          result = store_->WriteSeriesMetadata(cbctSeriesId, kCbctRegistrationsMetadata, Compact(array), revision);
        }
        else if (existed)
        {
          result = store_->DeleteSeriesMetadataAt(cbctSeriesId, kCbctRegistrationsMetadata, revision);
        }
      }
      if (result == WriteResult::Conflict)
      {
        continue;  // another writer came in between: apply the change to what it wrote
      }
      if (result == WriteResult::Gone)
      {
        CacheLocked(cbctSeriesId, Entries());
        return Updated::Gone;
      }
      CacheLocked(cbctSeriesId, std::move(entries));
      return Updated::Written;
    }
    throw Exception(ErrorKind::Server, "the registrations of CBCT " + cbctSeriesId +
                    " kept changing under this node's writes; try again");
  }

  bool ResultRegistry::UpdateOwnLocked(const std::string& entryId, const std::function<void(RegistrationEntry&)>& change)
  {
    const RegistrationEntry* cached = FindLocked(entryId);
    if (cached == nullptr)
    {
      return false;
    }
    const std::string cbct = cached->cbct;
    bool applied = false;
    const Updated updated = UpdateLocked(cbct, [&](Entries& entries) {
      applied = false;
      for (RegistrationEntry& entry : entries)
      {
        if (entry.id == entryId && entry.IsLive() && entry.node == settings_.node)
        {
          change(entry);
          entry.time = UtcTimestamp();
          applied = true;
        }
      }
      return applied;
    });
    return applied && updated == Updated::Written;
  }

  ResultRegistry::Claim ResultRegistry::ClaimRegistration(const ClaimRequest& request)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Claim claim;
    UpdateLocked(request.cbct, [&](Entries& entries) {
      const int64_t now = Now();
      const ClaimDecision decision = DecideClaim(entries, request.key, request.automatic, request.force, now);
      if (decision.action == ClaimAction::Answer)
      {
        claim = Claim{false, false, entries[decision.index]};
        return false;
      }
      if (decision.action == ClaimAction::TakeOver)
      {
        TakeLease(entries[decision.index], settings_, now);
        claim = Claim{true, true, entries[decision.index]};
        liveSince_.emplace(claim.entry.id, lastChange_);
        return true;
      }
      for (RegistrationEntry& stale : entries)
      {
        if (stale.key == request.key && LeaseExpired(stale, now))
        {
          stale.state = EntryState::Cancelled;  // a forced request replaces a dead node's claim
          stale.error = "replaced by a forced request after the lease of " + stale.node + " ran out";
        }
      }
      const uint64_t micros = static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(
                                                      std::chrono::system_clock::now().time_since_epoch()).count());
      lastSequence_ = std::max(lastSequence_ + 1, micros);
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
      TakeLease(entry, settings_, now);
      entries.push_back(entry);
      claim = Claim{true, false, entry};
      liveSince_.emplace(entry.id, lastChange_);
      return true;
    });
    return claim;
  }

  std::vector<RegistrationEntry> ResultRegistry::OwnLive() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<RegistrationEntry> own;
    for (const auto& [cbct, entries] : byCbct_)
    {
      std::copy_if(entries.begin(), entries.end(), std::back_inserter(own),
                   [&](const RegistrationEntry& e) { return e.IsLive() && e.node == settings_.node; });
    }
    return own;
  }

  std::vector<RegistrationEntry> ResultRegistry::Expired() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t now = Now();
    std::vector<RegistrationEntry> expired;
    for (const auto& [cbct, entries] : byCbct_)
    {
      std::copy_if(entries.begin(), entries.end(), std::back_inserter(expired),
                   [&](const RegistrationEntry& e) { return LeaseExpired(e, now); });
    }
    return expired;
  }

  bool ResultRegistry::Renew(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const int64_t now = Now();
    return UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) { TakeLease(entry, settings_, now); });
  }

  std::optional<RegistrationEntry> ResultRegistry::TakeOver(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const RegistrationEntry* cached = FindLocked(entryId);
    if (cached == nullptr)
    {
      return std::nullopt;
    }
    std::optional<RegistrationEntry> taken;
    UpdateLocked(cached->cbct, [&](Entries& entries) {
      taken.reset();
      const int64_t now = Now();
      for (RegistrationEntry& entry : entries)
      {
        if (entry.id == entryId && LeaseExpired(entry, now))
        {
          TakeLease(entry, settings_, now);
          taken = entry;
          liveSince_.emplace(entry.id, lastChange_);
        }
      }
      return taken.has_value();
    });
    return taken;
  }

  bool ResultRegistry::IsOwnedHere(const std::string& entryId) const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const RegistrationEntry* entry = const_cast<ResultRegistry*>(this)->FindLocked(entryId);
    return entry != nullptr && entry->IsLive() && entry->node == settings_.node;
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
    UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) { entry.jobId = jobId; });
  }

  bool ResultRegistry::BeginCommit(const std::string& entryId, const std::vector<std::string>& outputUids)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) {
      entry.state = EntryState::Committing;
      entry.outputUids = outputUids;
    });
  }

  namespace
  {
    // The newer claim wins, whichever job finished first.
    void Supersede(std::vector<RegistrationEntry>& entries, RegistrationEntry& committed)
    {
      for (RegistrationEntry& other : entries)
      {
        if (&other == &committed || other.key.base != committed.key.base || !IsVisible(other))
        {
          continue;
        }
        RegistrationEntry& older = other.sequence < committed.sequence ? other : committed;
        const RegistrationEntry& newer = &older == &other ? committed : other;
        older.state = EntryState::Superseded;
        older.supersededBy = newer.id;
      }
    }
  }

  bool ResultRegistry::Commit(const std::string& entryId, const Json::Value& record)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const RegistrationEntry* cached = FindLocked(entryId);
    if (cached == nullptr)
    {
      return false;
    }
    bool committed = false;
    const Updated updated = UpdateLocked(cached->cbct, [&](Entries& entries) {
      committed = false;
      for (RegistrationEntry& entry : entries)
      {
        if (entry.id == entryId && entry.state == EntryState::Committing && entry.node == settings_.node)
        {
          entry.state = EntryState::Committed;
          entry.record = record;
          entry.outputUids.clear();  // the record names the outputs now
          entry.time = UtcTimestamp();
          Supersede(entries, entry);
          committed = true;
          break;
        }
      }
      return committed;
    });
    return committed && updated == Updated::Written;
  }

  void ResultRegistry::Fail(const std::string& entryId, const std::string& error)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) {
      entry.state = EntryState::Failed;
      entry.error = error;
      entry.outputUids.clear();
    });
  }

  void ResultRegistry::Cancel(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) {
      entry.state = EntryState::Cancelled;
      entry.outputUids.clear();
    });
  }

  void ResultRegistry::Requeue(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    UpdateOwnLocked(entryId, [&](RegistrationEntry& entry) {
      entry.state = EntryState::Queued;
      entry.outputUids.clear();
    });
  }

  void ResultRegistry::Remove(const std::string& entryId)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const RegistrationEntry* cached = FindLocked(entryId);
    if (cached == nullptr)
    {
      return;
    }
    UpdateLocked(cached->cbct, [&](Entries& entries) {
      const auto found = std::find_if(entries.begin(), entries.end(), [&](const RegistrationEntry& e) {
        return e.id == entryId && e.IsLive() && e.node == settings_.node;
      });
      if (found == entries.end())
      {
        return false;
      }
      entries.erase(found);
      return true;
    });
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
      deletedOutputs_.erase(seriesId);  // its metadata went with it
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
        deletedOutputs_[cbct].insert(seriesId);
        changed = true;
      }
    }
    return changed;
  }

  void ResultRegistry::SaveChanges()
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::map<std::string, std::set<std::string>> deleted = std::move(deletedOutputs_);
    deletedOutputs_.clear();
    for (const auto& [cbct, outputs] : deleted)
    {
      // Whichever node wrote them: a registration whose output is gone is forgotten.
      UpdateLocked(cbct, [&](Entries& entries) {
        const size_t before = entries.size();
        entries.erase(std::remove_if(entries.begin(), entries.end(),
                                     [&](const RegistrationEntry& e) {
                                       return IsVisible(e) && std::any_of(outputs.begin(), outputs.end(),
                                                                          [&](const std::string& s) { return HasOutput(e, s); });
                                     }),
                      entries.end());
        return entries.size() != before;
      });
    }
    if (indexUnsaved_)
    {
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
    // Not beyond where this node's running claims began: after a crash, the start then scans the
    // series their jobs uploaded (the pending marks of an interrupted commit).
    int64_t saved = lastChange_;
    for (auto since = liveSince_.begin(); since != liveSince_.end();)
    {
      const RegistrationEntry* entry = FindLocked(since->first);
      if (entry == nullptr || !entry->IsLive() || entry->node != settings_.node)
      {
        since = liveSince_.erase(since);
      }
      else
      {
        saved = std::min(saved, since->second);
        ++since;
      }
    }
    index["Last"] = static_cast<Json::Int64>(saved);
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
      record["Node"] = entry.node;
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
