#pragma once
// A registration's results become the three DICOM objects the product stores: the Deformable
// Spatial Registration, the corrected CBCT series (DERIVED) and, when the CT came with an
// RTSTRUCT, the structures propagated onto the CBCT. New objects only; the sources' UIDs are
// referenced, never reused.
#include "CaseReading.h"
#include "DicomTypes.h"
#include "Params.h"
#include "RegisterCase.h"

#include <optional>
#include <string>
#include <vector>

namespace disc
{
  // Series descriptions of the outputs (orthanc.json's "OutputSeriesDescriptions").
  struct OutputDescriptions
  {
    std::string registration = "DISC deformable registration";
    std::string correctedCbct = "DISC corrected CBCT";
    std::string structureSet = "DISC propagated structures";
  };

  struct DicomOutputs
  {
    DicomInstance registration;
    std::vector<DicomInstance> correctedCbct;
    std::optional<DicomInstance> structureSet;
    std::string correctedSeriesUid;  // known before upload, so the auto trigger can skip it
  };

  // `mode` is the one the result was made with (it names the correction in the corrected
  // CBCT's Derivation Description); `softwareVersions` goes into the REG.
  DicomOutputs WriteDicomCase(const DicomCase& input, const CaseResult& result, Mode mode,
                              const OutputDescriptions& descriptions, const std::string& softwareVersions);
}
