#pragma once
// The peers (PeerRuns.h) on one simulated case, as rows of the report beside DISC and demons.
#include "CaseRun.h"

namespace disc
{
  // Appends a run and a result per peer that succeeded, a failure line per peer that did not.
  void RunPeersOnCase(const ReportOptions& options, const SyntheticCase& c, const std::string& tag, const LogSink& log,
                      std::vector<MethodRun>& runs, std::vector<MethodResult>& results,
                      std::vector<std::string>& failures);
}
