#pragma once
// Every registration the plugin was asked for, from the claim to the commit, keyed on content
// (RegistrationKey.h), kept where Orthanc keeps the data: the entries of a CBCT are a JSON
// array in the CBCT series' metadata (kCbctRegistrationsMetadata), so they go when the CBCT
// goes, and any Orthanc sharing the index sees them; a global property (saved through the
// injected IndexSaver) only lists the CBCTs that have entries, so that start-up reads them
// without scanning every series.
//
// An entry's life: Queued (claimed, a job will run or runs) -> Committing (its output
// SeriesInstanceUIDs journaled before the first upload) -> Committed (visible: listed, linked).
// A job that fails is Failed, one the user cancels is Cancelled, a pause or restart puts it
// back to Queued; a newer registration of the same CT, CBCT, RTSTRUCT and parameters (a series
// that grew) makes the older one Superseded. Only Committed and Superseded entries are listed.
// Every change is saved at once (one metadata write of the CBCT's array).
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

    // `store` null: in memory only.
    ResultRegistry(IResultStore* store, IndexSaver saveIndex);

    // Reads the index and the entries of each CBCT in it (CBCTs deleted meanwhile drop out).
    // False (and empty) when `index` is not one this registry wrote.
    bool Load(const std::string& index);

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
      RegistrationEntry entry;
    };

    // Exactly once: the newest entry of the key answers unless `force`: a committed or live one
    // always; a failed or cancelled one only an automatic request (a person may try again).
    Claim ClaimRegistration(const ClaimRequest& request);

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
    RegistrationEntry* FindLocked(const std::string& entryId);
    void SaveLocked(const std::string& cbctSeriesId);
    void SaveIndexLocked();
    void SupersedeLocked(RegistrationEntry& committed);
    template <typename Visit>
    void ForEachVisibleLocked(Visit visit) const;

    IResultStore* store_;
    IndexSaver saveIndex_;
    mutable std::mutex mutex_;
    std::map<std::string, std::vector<RegistrationEntry>> byCbct_;
    std::set<std::string> unsaved_;  // CBCTs changed by OnSeriesDeleted
    bool indexUnsaved_ = false;
    uint64_t lastSequence_ = 0;
  };
}
