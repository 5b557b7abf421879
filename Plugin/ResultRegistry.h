#pragma once
// Every registration the plugin was asked for, from the claim to the commit, keyed on content
// (RegistrationKey.h), kept where Orthanc keeps the data: the entries of a CBCT are a JSON
// array in the CBCT series' metadata (kCbctRegistrationsMetadata), so they go when the CBCT
// goes, and every Orthanc sharing the index (several nodes on PostgreSQL) sees them. That
// metadata is the one source of truth; this class holds a cache of it. Every change is a
// compare-and-swap of the CBCT's array on Orthanc's revision (IResultStore::WriteSeriesMetadata),
// re-read and re-applied on a conflict, so two nodes (or two threads) changing one CBCT's
// registrations never lose each other's change.
//
// An entry's life: Queued (claimed by a node, a job will run or runs) -> Committing (its output
// SeriesInstanceUIDs journaled before the first upload) -> Committed (visible: listed, linked).
// A job that fails is Failed, one the user cancels is Cancelled, a pause or restart puts it
// back to Queued; a newer registration of the same CT, CBCT, RTSTRUCT and parameters (a series
// that grew) makes the older one Superseded. Only Committed and Superseded entries are listed.
// A live entry names its node and lease (ClaimRules.h): only that node changes its state, so a
// node that lost its claim (its lease ran out and another node took the entry over) cannot
// commit. The cache learns other nodes' changes through Refresh (the change log, DiscPlugin).
//
// The index (a per-node Orthanc global property, saved through the injected IndexSaver) lists
// the CBCTs known to have entries and the last change of Orthanc's log this node has read, so
// that a start reads those CBCTs and the changes since, not every series of the PACS.
#include "ClaimRules.h"
#include "DicomStore.h"
#include "RegistrationKey.h"
#include "ResultStore.h"

#include <json/value.h>

#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace disc
{
  enum class EntryState
  {
    Queued,
    Committing,
    Committed,
    Failed,
    Cancelled,
    Superseded
  };
  const char* ToString(EntryState state);

  struct RegistrationEntry
  {
    std::string id;  // unique, also across restarts
    RegistrationKey key;
    std::string ct;
    std::string cbct;
    std::string patient;    // Orthanc patient identifier
    std::string patientId;  // DICOM PatientID
    EntryState state = EntryState::Queued;
    uint64_t sequence = 0;  // claim order (microseconds since the epoch, made unique)
    std::string jobId;      // the latest job that ran it
    std::string time;       // of the last change
    Json::Value request;    // how to submit it again: CT, CBCT, RTSTRUCT, Parameters, Priority, Automatic
    std::vector<std::string> outputUids;  // the commit's journal
    Json::Value record;     // the job's content, once committed
    std::string error;
    std::string supersededBy;  // entry id
    std::string node;          // the node that claimed it (runs or ran it)
    int64_t leaseUntil = 0;    // while live: seconds since the epoch

    bool IsLive() const
    {
      return state == EntryState::Queued || state == EntryState::Committing;
    }
  };

  Json::Value EntryToJson(const RegistrationEntry& entry);
  bool EntryFromJson(RegistrationEntry& entry, const Json::Value& json);

  class ResultRegistry
  {
  public:
    using IndexSaver = std::function<void(const std::string& serialized)>;
    using Clock = std::function<int64_t()>;  // seconds since the epoch

    // `store` null: in memory only.
    ResultRegistry(IResultStore* store, IndexSaver saveIndex);

    // This node's name and lease; `clock` null: the system clock.
    void Configure(const ClaimSettings& settings, Clock clock = nullptr);
    const ClaimSettings& Settings() const
    {
      return settings_;
    }

    // Reads the index and the entries of each CBCT in it (CBCTs deleted meanwhile drop out).
    // False (and empty) when `index` is not one this registry wrote.
    bool Load(const std::string& index);
    // The last change of Orthanc's log that the cache has followed (0: none); saves the index
    // when it or the set of CBCTs changed. The index keeps the position where this node's oldest
    // running claim began, if earlier, so that a start after a crash scans what its job uploaded.
    int64_t LastChange() const;
    void SetLastChange(int64_t sequence);
    // Re-reads a series' entries into the cache (written by another node); true when it has some.
    bool Refresh(const std::string& seriesId);

    struct ClaimRequest
    {
      RegistrationKey key;
      std::string ct;
      std::string cbct;
      std::string patient;
      std::string patientId;
      Json::Value request;
      bool automatic = false;
      bool force = false;
    };
    struct Claim
    {
      bool isNew = false;       // false: `entry` is the registration that answers the request
      bool takenOver = false;   // new here, but an expired claim of another node: clean its journal first
      RegistrationEntry entry;
    };

    // Exactly once, on all nodes (ClaimRules.h, DecideClaim): the newest entry of the key
    // answers unless `force`. Throws Exception(Server) when the CBCT's registrations change
    // too fast to get a word in.
    Claim ClaimRegistration(const ClaimRequest& request);

    // Live entries of this node (to renew) and of any node whose lease ran out (to take over).
    std::vector<RegistrationEntry> OwnLive() const;
    std::vector<RegistrationEntry> Expired() const;
    // Extends this node's lease; false when the entry is not this node's and live any more.
    bool Renew(const std::string& entryId);
    // An expired live entry becomes this node's; the entry as taken over, or none when another
    // node renewed or took it first.
    std::optional<RegistrationEntry> TakeOver(const std::string& entryId);
    // A live entry of this node, as far as the cache knows (a job stops when it is not).
    bool IsOwnedHere(const std::string& entryId) const;

    // The changes below apply only to a live entry of this node (the others are no-ops).
    void SetJob(const std::string& entryId, const std::string& jobId);
    // False when the entry is gone (its CBCT was deleted): nothing must be uploaded.
    bool BeginCommit(const std::string& entryId, const std::vector<std::string>& outputUids);
    // False when the entry is not committing any more (gone).
    bool Commit(const std::string& entryId, const Json::Value& record);
    void Fail(const std::string& entryId, const std::string& error);
    void Cancel(const std::string& entryId);
    void Requeue(const std::string& entryId);
    void Remove(const std::string& entryId);

    std::optional<RegistrationEntry> Find(const std::string& entryId) const;
    std::vector<RegistrationEntry> Live() const;
    std::vector<RegistrationEntry> Visible() const;  // committed and superseded
    bool HasEntries(const std::string& cbctSeriesId) const;

    // From the change callback, so without calling Orthanc: forgets a deleted CBCT, and the
    // registrations whose outputs were deleted. True when SaveChanges has something to save.
    bool OnSeriesDeleted(const std::string& seriesId);
    void SaveChanges();

    // Records of the visible registrations, newest first; empty filters match everything.
    Json::Value List(const std::string& patientId, const std::string& cbctSeriesId) const;
    // Those where the series is the CT, the CBCT or an output.
    Json::Value ForSeries(const std::string& seriesId) const;

    // An output of a visible registration, or one being uploaded (journaled).
    bool IsOutput(const StoredSeries& series) const;

    size_t Size() const;  // visible registrations

  private:
    using Entries = std::vector<RegistrationEntry>;
    enum class Updated
    {
      Written,
      Unchanged,  // `change` declined
      Gone        // the CBCT does not exist (any more)
    };

    RegistrationEntry* FindLocked(const std::string& entryId);
    // Applies `change` to the CBCT's entries as stored now (compare-and-swap, re-applied after a
    // conflict); `change` returns false to write nothing. The cache follows the store.
    Updated UpdateLocked(const std::string& cbctSeriesId, const std::function<bool(Entries&)>& change);
    // Applies `change` to a live entry of this node.
    bool UpdateOwnLocked(const std::string& entryId, const std::function<void(RegistrationEntry&)>& change);
    bool ReadLocked(Entries& entries, std::string& revision, const std::string& cbctSeriesId);
    void CacheLocked(const std::string& cbctSeriesId, Entries entries);
    void SaveIndexLocked();
    int64_t Now() const;
    template <typename Visit>
    void ForEachVisibleLocked(Visit visit) const;

    IResultStore* store_;
    IndexSaver saveIndex_;
    ClaimSettings settings_;
    Clock clock_;
    mutable std::mutex mutex_;
    std::map<std::string, Entries> byCbct_;
    std::map<std::string, std::set<std::string>> deletedOutputs_;  // by CBCT, noted by OnSeriesDeleted
    bool indexUnsaved_ = false;
    uint64_t lastSequence_ = 0;
    int64_t lastChange_ = 0;
    std::map<std::string, int64_t> liveSince_;  // this node's claims: the last change when each began
  };
}
