#pragma once
// Structures -> RTSTRUCT on an image series with DCMTK: ROI identity kept; every contour is
// attached to the image slice whose plane it lies on (Contour Image Sequence); the Referenced Frame
// of Reference / RT Referenced Study / Series sequences name the series and all its instances.
#include "DicomTypes.h"
#include "Volume.h"
#include "Structure.h"

#include <string>
#include <vector>

namespace disc
{
  struct RtStructOptions
  {
    std::string label = "DISC PROPAGATED";  // Structure Set Label (SH, at most 16 characters)
    std::string name = "DISC propagated";
    std::string description = "Propagated by deformable image registration (DISC)";
    std::string seriesInstanceUid;  // empty: a new series
    int seriesNumber = 1;
    std::string seriesDescription = "DISC propagated structures";
    std::string manufacturer = "DISC-Orthanc";
  };

  // `imageSeries` is the series the contours lie on (its patient, study, frame of reference and
  // instances in slice order); `imageGrid` its geometry (slice k = imageSeries.sopInstanceUids[k]).
  // Throws disc::Exception(BadInput) when there is no structure or the grid and the series disagree
  // in slice count; a structure without contours is written as an ROI with no Contour Sequence.
  DicomInstance WriteRtStruct(const std::vector<Structure>& structures, const SeriesInfo& imageSeries,
                              const Geometry& imageGrid, const RtStructOptions& options);
}
