#pragma once
// Structures -> RTSTRUCT on an image series with DCMTK: ROI identity kept; every contour is
// attached to the image slice whose plane it lies on (Contour Image Sequence); the Referenced Frame
// of Reference / RT Referenced Study / Series sequences name the series and all its instances.
// The Approval module (PS3.3 C.8.8.16) says whether a person has reviewed it; a propagated set is
// UNAPPROVED and names the set it came from (Predecessor Structure Set Sequence).
#include "DicomTypes.h"
#include "Volume.h"
#include "Structure.h"

#include <string>
#include <vector>

namespace disc
{
  // ROI Observation Label (SH, at most 16 characters) and Description (ST) of one structure.
  struct RoiObservationText
  {
    std::string label;
    std::string description;
  };

  struct RtStructOptions
  {
    std::string label = "DISC PROPAGATED";  // Structure Set Label (SH, at most 16 characters)
    std::string name = "DISC propagated";
    std::string description = "Propagated by deformable image registration (DISC)";
    std::string seriesInstanceUid;  // empty: a new series
    int seriesNumber = 1;
    std::string seriesDescription = "DISC propagated structures";
    std::string manufacturer = "DISC-Orthanc";
    std::string approvalStatus = "UNAPPROVED";  // or APPROVED / REJECTED (then with review attributes)
    std::string predecessorSopInstanceUid;  // the RTSTRUCT these were derived from; empty: none
    std::vector<RoiObservationText> observations;  // empty, or one per structure, in order
  };

  // Observation text of a propagated structure: label PROPAGATED, or CLIPPED <n>% when only
  // that share of its propagated volume lies in the CBCT's image (it is cut at the field of view);
  // the description says where it came from and what was kept.
  RoiObservationText PropagationObservation(const std::string& sourceRoiName, double shareKept);

  // Structure Set Description of a propagated set: from which set, onto which series, unapproved.
  std::string PropagatedSetDescription(const std::string& sourceLabel, const SeriesInfo& imageSeries);

  // `imageSeries` is the series the contours lie on (its patient, study, frame of reference and
  // instances in slice order); `imageGrid` its geometry (slice k = imageSeries.sopInstanceUids[k]).
  // Throws disc::Exception(BadInput) when there is no structure or the grid and the series disagree
  // in slice count, BadParameter for a label over 16 characters, an unknown approval status or
  // observations that are not one per structure; a structure without contours is written as an
  // ROI with no Contour Sequence.
  DicomInstance WriteRtStruct(const std::vector<Structure>& structures, const SeriesInfo& imageSeries,
                              const Geometry& imageGrid, const RtStructOptions& options);
}
