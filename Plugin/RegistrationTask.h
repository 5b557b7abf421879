#pragma once
// One registration from DICOM bytes to DICOM bytes, without Orthanc: read the CT and CBCT
// series (disc_dicom), run the CT -> CBCT pipeline (rigid, resample, DIR), then encode the
// three results: the Deformable Spatial Registration, the corrected CBCT series and the
// RTSTRUCT propagated onto the CBCT. Either all outputs are produced or Run throws.
#include "Configuration.h"
#include "DicomTypes.h"
#include "Log.h"
#include "Params.h"
#include "RegGrid.h"

#include <json/value.h>

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace disc
{
  struct RegistrationTaskInput
  {
    std::vector<std::string> ctFiles;    // one DICOM file each
    std::vector<std::string> cbctFiles;
    std::optional<std::string> structureSetFile;  // RTSTRUCT on the CT
    RegistrationParams parameters;
    OutputDescriptions descriptions;
    double regGridSpacingMm = kDefaultVectorGridSpacingMm;  // "RegGridSpacing"
  };

  struct RegistrationTaskOutput
  {
    DicomInstance registration;
    std::vector<DicomInstance> correctedCbct;
    std::optional<DicomInstance> structureSet;
    std::string correctedSeriesUid;  // known before upload, so the auto trigger can skip it
    Json::Value metrics;   // rigid stage, deformable stage, structures
    std::string device;    // "cuda" or "cpu"
    double seconds = 0;
  };

  // `fraction` of the whole task (0..1) and a short description of the current stage.
  using TaskProgress = std::function<void(double fraction, const std::string& stage)>;

  // Throws disc::Exception: BadInput for unusable series (message says which one and why),
  // Cancelled when the flag was raised, Device when the requested back end cannot run.
  RegistrationTaskOutput RunRegistrationTask(const RegistrationTaskInput& input, const TaskProgress& progress,
                                             const std::atomic<bool>* cancel, const LogSink& log);
}
