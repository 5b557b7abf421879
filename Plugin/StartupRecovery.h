#pragma once
// What the plugin does at start-up, before any job runs, so that an interrupted commit leaves
// nothing visible and no CBCT is forgotten:
//  1. the outputs a live (queued or committing) entry of this node journaled are deleted,
//     unless a mark names another entry, and the entry is queued again (it is then
//     resubmitted); live entries of other nodes are theirs, or taken over when their lease
//     runs out (RemoveJournaledOutputs does the same cleaning then);
//  2. every scanned series marked "pending" whose entry did not commit is deleted (e.g. its
//     CBCT was deleted during the upload); a pending mark of a committed entry is completed;
//  3. visible registrations whose outputs are gone are forgotten (deleted while stopped);
//  4. CBCT candidates: scanned series with neither entries nor a mark, for the automatic trigger.
// The scanned series: those Orthanc's change log shows as new since this node last looked (the
// caller reads the log), or every series when there is no such point (a node's first start,
// a change log cleared): only then does the start read the metadata of every series.
// Pure over IResultStore, so the unit tests drive it with an in-memory store.
#include "ResultRegistry.h"
#include "ResultStore.h"

#include <string>
#include <vector>

namespace disc
{
  struct RecoveryReport
  {
    std::vector<std::string> deletedSeries;    // debris removed
    std::vector<std::string> completedMarks;   // pending marks of committed entries
    size_t forgottenRegistrations = 0;         // their outputs were gone
    std::vector<std::string> unregistered;     // series without entries or mark
    std::vector<RegistrationEntry> toResubmit; // live entries, queued again
  };

  // `scan` null: every series.
  RecoveryReport RecoverAtStartup(ResultRegistry& registry, IResultStore& store,
                                  const std::vector<std::string>* scan = nullptr);

  // Deletes what `entry`'s journal names (series of those UIDs unmarked or marked by the entry);
  // returns the series deleted.
  std::vector<std::string> RemoveJournaledOutputs(const RegistrationEntry& entry, IResultStore& store);
}
