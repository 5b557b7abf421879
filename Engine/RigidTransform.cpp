#include "RigidTransform.h"

#include <algorithm>
#include <cmath>

namespace disc
{
  Vec3 RigidTransform::Apply(const Vec3& point) const
  {
    Vec3 out = translation;
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        out[r] += matrix[r][c] * point[c];
      }
    }
    return out;
  }

  Mat4 RigidTransform::Homogeneous() const
  {
    Mat4 m{};
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        m[r][c] = matrix[r][c];
      }
      m[r][3] = translation[r];
    }
    m[3][3] = 1;
    return m;
  }

  double RigidTransform::RotationAngleDegrees() const
  {
    const double trace = matrix[0][0] + matrix[1][1] + matrix[2][2];
    const double cosine = std::clamp((trace - 1) / 2, -1.0, 1.0);
    return std::acos(cosine) * 180.0 / M_PI;
  }
}
