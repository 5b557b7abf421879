#pragma once
// A rigid mapping between two LPS frames, p -> matrix * p + translation (mm). In the pipeline it
// maps a CBCT point to the CT point (pull convention, as the displacement field does).
#include "Geometry.h"

#include <array>

namespace disc
{
  using Mat4 = std::array<std::array<double, 4>, 4>;  // row-major, last row 0 0 0 1

  struct RigidTransform
  {
    Mat3 matrix{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    Vec3 translation{{0, 0, 0}};

    Vec3 Apply(const Vec3& point) const;

    // The homogeneous 4x4 matrix (the form of DICOM's Frame of Reference Transformation Matrix).
    Mat4 Homogeneous() const;

    // The rotation angle about the rotation axis, in degrees (0 for the identity).
    double RotationAngleDegrees() const;
  };
}
