#pragma once
// disc-report's arguments.
#include "Params.h"
#include "PeerRuns.h"
#include "SyntheticCase.h"

#include <cstdint>
#include <string>
#include <vector>

namespace disc
{
  struct ReportOptions
  {
    std::string out;                   // report folder (must not exist)
    std::vector<uint64_t> seeds{{1, 2, 3}};
    std::vector<std::string> caseFolders;  // cases written by disc-simulate, scored after the seeds
    CaseOptions caseOptions;           // seed replaced per case
    RegistrationParams params;         // mode replaced per run (DISC, then plain demons)
    PeerSettings peers;                // other programs on the same cases (names empty: none)
    bool identity = false;             // also register each CBCT to its own primary (truth = identity)
    bool artefactFree = false;         // also register each CT to its case's artefact-free primary
    int threads = 0;
    std::string realCase;              // the shared pancreas CT/CBCT folder, scored when given
    int realShrink = 1;                // in-plane block averaging of the real CBCT (CPU time)
    std::string commandLine;           // as typed, for the report
    bool help = false;
  };

  // Throws disc::Exception(BadParameter) naming the bad argument.
  ReportOptions ParseReportOptions(int argc, char** argv);

  extern const char* const kReportUsage;
}
