#pragma once
// Reads back a Deformable Spatial Registration (see RegWriter.h for the direction semantics).
#include "DicomTypes.h"
#include "Volume.h"
#include "RigidTransform.h"

#include <string>
#include <vector>

namespace disc
{
  struct DeformableRegistrationContents
  {
    PatientStudy study;
    std::string sopInstanceUid;
    std::string seriesInstanceUid;
    std::string registeredFrameOfReferenceUid;  // the REG's Frame of Reference UID
    std::string sourceFrameOfReferenceUid;      // of the item holding the grid
    std::vector<InstanceReference> registeredImages;  // Referenced Image Sequence, registered frame
    std::vector<InstanceReference> sourceImages;      // Referenced Image Sequence, source frame
    Mat4 preDeformation;   // identity when absent
    Mat4 postDeformation;  // identity when absent
    Geometry grid;         // Image Position/Orientation, Grid Dimensions/Resolution
    std::vector<float> vectors;  // Vector Grid Data as stored: 3 LPS mm offsets per grid point

    // The engine's form of the same mapping, x -> R(x + u(x)): R = M_post M_pre and
    // u(x) = L_pre^-1 D(x) along the grid axes (L_pre = linear part of M_pre).
    RigidTransform RegisteredToSource() const;
    DisplacementField EngineField() const;
  };

  // Throws disc::Exception(BadInput) naming what is missing or inconsistent.
  DeformableRegistrationContents ReadDeformableRegistration(const std::string& bytes);
}
