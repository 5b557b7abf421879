#pragma once
// Deformable Spatial Registration (SOP class 1.2.840.10008.5.1.4.1.1.66.3) with DCMTK.
//
// Direction semantics (PS3.3 C.20.3.1.1): a point x of the Registered RCS is mapped to the Source
// RCS by  x_source = M_post (M_pre x + D(i,j,k)),  where D is the Vector Grid Data at the grid
// point x = (i,j,k) and the result "addresses the sample point within the Source RCS"; i.e. the
// object says where to sample the source to fill the registered frame (pull convention).
// Here the Registered RCS is the CBCT's frame of reference (the REG's own Frame of Reference UID),
// the Source RCS is the CT's (Source Frame of Reference UID). The engine maps a CBCT point x to the
// CT point R(x + u(x)) = R x + L u(x), with R = cbctToCt (linear part L) and u its pull field. So we
// write M_pre = R (the rigid pre-alignment), no post matrix (identity), and D(x) = L u(x): float32
// offsets in LPS mm, at the voxel centres of the CBCT grid, x fastest.
// The Deformable Registration Sequence has two items: the registered frame itself (identity,
// "Frame of Reference Identity", Referenced Image Sequence = the CBCT slices) and the CT (the
// matrix and grid above, "Image Content-based Alignment", Referenced Image Sequence = the CT
// slices). Both series are also listed in the Common Instance Reference module.
#include "DicomTypes.h"
#include "Volume.h"
#include "RigidTransform.h"

#include <string>

namespace disc
{
  struct DeformableRegistrationInput
  {
    SeriesInfo fixed;   // CBCT: the registered frame; the REG joins its patient and study
    SeriesInfo moving;  // CT: the source frame
    RigidTransform cbctToCt;
    const DisplacementField* field = nullptr;  // the engine's field, on the CBCT grid
    // The grid holds every gridStep-th CBCT voxel along each axis (1: the CBCT grid itself). A
    // 512x512x134 CBCT makes a 420 MB object at step 1, 53 MB at step 2.
    int gridStep = 1;

    std::string seriesInstanceUid;  // empty: a new series
    int seriesNumber = 1;
    std::string seriesDescription = "DISC deformable registration";
    std::string contentLabel = "DISC_DIR";  // CS, at most 16: upper case, digits, '_' and ' '
    std::string contentDescription = "CT to CBCT deformable registration (DISC)";
    std::string comment;  // Frame of Reference Transformation Comment; empty: none
    std::string manufacturer = "DISC-Orthanc";
    std::string modelName = "DISC-Orthanc";
    std::string deviceSerialNumber = "1";
    std::string softwareVersions = "0.1.0";
  };

  // Throws disc::Exception(BadInput) when the field is missing, its grid size does not match the
  // CBCT slice count, or a frame of reference UID is empty; BadParameter for a gridStep below 1 or
  // a content label longer than 16 characters.
  DicomInstance WriteDeformableRegistration(const DeformableRegistrationInput& input);
}
