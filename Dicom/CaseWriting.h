#pragma once
// A registration's results become the three DICOM objects the product stores: the Deformable
// Spatial Registration (its vector grid resampled to the configured spacing), the corrected CBCT
// series (derived slice by slice from the source CBCT, whose attributes it keeps) and, when the
// CT came with an RTSTRUCT, the structures propagated onto the CBCT (UNAPPROVED, flagged where
// the field of view cut them). New objects only; the sources' UIDs are referenced, never reused.
#include "CaseReading.h"
#include "DicomTypes.h"
#include "Params.h"
#include "RegGrid.h"
#include "RegisterCase.h"
#include "RtStructWriter.h"

#include <optional>
#include <string>
#include <vector>

namespace disc
{
  // Series descriptions of the outputs (orthanc.json's "OutputSeriesDescriptions"); each gets
  // " of <CBCT description> (series <n>)" appended, so fractions can be told apart.
  struct OutputDescriptions
  {
    std::string registration = "DISC deformable registration";
    std::string correctedCbct = "DISC corrected CBCT";
    std::string structureSet = "DISC propagated structures";
  };

  struct OutputOptions
  {
    OutputDescriptions descriptions;
    double regGridSpacingMm = kDefaultVectorGridSpacingMm;  // "RegGridSpacing"
    std::string softwareVersions;                           // into the REG and the corrected CBCT
  };

  struct DicomOutputs
  {
    DicomInstance registration;
    std::vector<DicomInstance> correctedCbct;
    std::optional<DicomInstance> structureSet;
    std::vector<RoiObservationText> structureObservations;  // per propagated structure, in order
    std::string correctedSeriesUid;  // known before upload, so the auto trigger can skip it
  };

  // `cbctFiles`: the CBCT's instances as read (the corrected series is derived from them);
  // `mode`: the one the result was made with (it names the correction in the corrected CBCT's
  // Derivation Description).
  DicomOutputs WriteDicomCase(const DicomCase& input, const std::vector<std::string>& cbctFiles,
                              const CaseResult& result, Mode mode, const OutputOptions& options);
}
