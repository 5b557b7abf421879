#pragma once
// A registration's inputs as DICOM files become the volumes and structures of the use case:
// the CT and CBCT series (one file each slice) and optionally the CT's RTSTRUCT.
#include "DicomTypes.h"
#include "RtStructReader.h"
#include "SeriesReader.h"

#include <optional>
#include <string>
#include <vector>

namespace disc
{
  struct DicomCase
  {
    CtSeries ct;
    CtSeries cbct;
    std::optional<StructureSet> structureSet;  // on the CT
  };

  // Throws Exception(BadInput) naming the unusable object ("The CBCT series cannot be used:
  // ...") and when the RTSTRUCT is not in the CT's frame of reference.
  DicomCase ReadDicomCase(const std::vector<std::string>& ctFiles, const std::vector<std::string>& cbctFiles,
                          const std::optional<std::string>& structureSetFile);
}
