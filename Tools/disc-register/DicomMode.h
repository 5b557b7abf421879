#pragma once
// disc-register on DICOM series folders as the plugin sees them: the CT, the CBCT and the CT's
// RTSTRUCT decoded by ReadDicomCase, the results encoded by WriteDicomCase (the REG, the
// corrected CBCT and the propagated RTSTRUCT), so the tool times every stage of a job except
// the PACS transfers. Only built with the DICOM layer (DCMTK).
#include "CaseReading.h"
#include "CaseWriting.h"

#include <optional>
#include <string>
#include <vector>

namespace disc
{
  struct DicomInputs
  {
    std::vector<std::string> ctFiles;    // whole files, as the plugin downloads them
    std::vector<std::string> cbctFiles;
    std::optional<std::string> structureSetFile;
  };

  // Throws disc::Exception(BadInput) naming a folder that holds no DICOM file or a file that
  // cannot be read.
  DicomInputs ReadDicomInputs(const std::string& ctFolder, const std::string& cbctFolder,
                              const std::optional<std::string>& structureSetPath);

  // Writes `outputs` under `folder` as registration/REG0000.dcm, corrected-cbct/CB*.dcm and
  // structures/RS0000.dcm; returns the names written, relative to `folder`.
  std::vector<std::string> WriteDicomOutputs(const DicomOutputs& outputs, const std::string& folder);
}
