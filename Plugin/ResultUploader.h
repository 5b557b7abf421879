#pragma once
// Stores a registration's outputs in Orthanc (POST /instances) under a pending mark: each
// output series carries kOutputMarkMetadata {"Entry", "Key", "CBCT", "State": "pending"} from
// its first instance on, and only MarkCommitted (after the registry committed the entry) turns
// it "committed". Discard deletes every series this upload created (always new series of ours,
// with UIDs the writer made; source data is never touched). What a crash leaves behind is
// found again through the mark or the registry's journal (StartupRecovery.h).
#include "CaseWriting.h"
#include "OutputMark.h"
#include "ResultStore.h"

#include <json/value.h>

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace disc
{
  struct UploadedResults
  {
    std::string registrationInstance;
    std::string registrationSeries;
    std::string correctedSeries;
    std::optional<std::string> structureSetInstance;
    std::optional<std::string> structureSetSeries;
  };

  class PendingUpload
  {
  public:
    PendingUpload(IResultStore& store, Json::Value pendingMark);

    // Throws Exception(Cancelled) when `cancel` is raised between two instances, and
    // Exception(Server) naming an instance Orthanc did not store; the caller then Discards.
    UploadedResults Store(const DicomOutputs& outputs, const std::atomic<bool>& cancel);

    void MarkCommitted();
    void Discard();  // idempotent

  private:
    std::string StoreInstance(const DicomInstance& instance, std::string* instanceId);

    IResultStore& store_;
    Json::Value mark_;
    std::vector<std::string> series_;  // created by this upload, in order
  };
}
