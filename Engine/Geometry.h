#pragma once
// Image geometry as DICOM and ITK define it: a voxel index (i,j,k) maps to the LPS point
//   p = origin + direction * diag(spacing) * (i,j,k)
// where the columns of `direction` are the unit vectors of the i, j and k axes in LPS.
#include <array>
#include <cstddef>
#include <optional>

namespace disc
{
  using Vec3 = std::array<double, 3>;
  using Mat3 = std::array<std::array<double, 3>, 3>;  // row-major: m[row][col]

  // The inverse of a 3x3 matrix (the adjugate over the determinant); none when singular.
  std::optional<Mat3> Inverse(const Mat3& m);

  struct Geometry
  {
    std::array<int, 3> size{{0, 0, 0}};
    Vec3 spacing{{1, 1, 1}};
    Vec3 origin{{0, 0, 0}};
    Mat3 direction{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};

    size_t VoxelCount() const
    {
      return static_cast<size_t>(size[0]) * size[1] * size[2];
    }

    size_t Index(int i, int j, int k) const
    {
      return (static_cast<size_t>(k) * size[1] + j) * size[0] + i;
    }

    Vec3 IndexToPoint(const Vec3& index) const;
    Vec3 PointToIndex(const Vec3& point) const;
    // A continuous index within the outer boundary of the voxels (-0.5 .. size - 0.5 on every axis).
    bool ContainsIndex(const Vec3& index) const;

    // Maps a vector expressed along the image axes (mm) to LPS (mm), and back.
    Vec3 AxesToLps(const Vec3& v) const;
    Vec3 LpsToAxes(const Vec3& v) const;

    // Same size, spacing, origin and direction (within a tolerance in mm / cosines).
    bool SameGridAs(const Geometry& other, double tolerance = 1e-4) const;

    // Throws disc::Exception if sizes are not positive, spacings not positive or the
    // direction is not orthonormal.
    void Validate(const char* what) const;
  };
}
