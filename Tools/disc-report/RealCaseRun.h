#pragma once
// The shared real case (TCIA Pancreatic-CT-CBCT-SEG patient 001): the planning CT's contours
// propagated to the CBCT by DISC and by plain demons, scored against the expert's CBCT contours,
// plus the method's image metrics (there is no ground-truth field).
#include "CaseRun.h"
#include "Evaluation.h"
#include "Log.h"
#include "ReportOptions.h"

#include <string>
#include <vector>

namespace disc
{
  struct RealStructureScores
  {
    std::string ctName;
    std::string cbctName;
    // Inside the voxels where CBCT and CT both have data; index: the delivered alignment (the
    // CBCT's frame as MIM aligned it, no registration), rigid only, demons, DISC.
    double dice[4] = {NAN, NAN, NAN, NAN};
    double hd95[4] = {NAN, NAN, NAN, NAN};
  };

  struct RealCaseOutcome
  {
    std::string folder;
    std::vector<MethodRun> runs;
    std::vector<RealStructureScores> structures;
    std::vector<PairScores> pairs;
    double validShare = 0;  // share of CBCT voxels where both images have data
    std::vector<Figure> figures;
  };

  // `folder` holds planning-ct/, cbct-cb07/, rtstruct-planning-ct/ and rtstruct-cbct-cb07/.
  RealCaseOutcome RunRealCase(const ReportOptions& options, const std::string& folder, const std::string& reportFolder,
                              const LogSink& log);

  // "Bowel_sm_planCT" and "Bowel_sm_CBCT" name the same organ: case-insensitive, without the suffix.
  std::string OrganKey(const std::string& roiName);
}
