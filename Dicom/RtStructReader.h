#pragma once
// RTSTRUCT -> structures (ROI identity and closed planar contours) with DCMTK.
#include "DicomTypes.h"
#include "Structure.h"

#include <string>
#include <vector>

namespace disc
{
  struct StructureSet
  {
    PatientStudy study;
    std::string sopInstanceUid;
    std::string seriesInstanceUid;
    std::string label;        // Structure Set Label
    std::string name;
    std::string description;
    std::string frameOfReferenceUid;          // of the first Referenced Frame of Reference item
    std::string referencedSeriesInstanceUid;  // image series the contours were drawn on, if given
    std::vector<InstanceReference> referencedImages;  // its Contour Image Sequence
    std::vector<Structure> structures;  // in Structure Set ROI Sequence order
  };

  // Only CLOSED_PLANAR (and CLOSEDPLANAR_XOR) contours are kept; points and open polylines are
  // skipped. Throws
  // disc::Exception(BadInput) when the data is not an RTSTRUCT or its ROI sequences are broken.
  StructureSet ReadRtStruct(const std::string& bytes);
}
