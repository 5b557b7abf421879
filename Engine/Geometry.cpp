#include "Geometry.h"

#include "Exception.h"

#include <cmath>
#include <string>

namespace disc
{
  std::optional<Mat3> Inverse(const Mat3& m)
  {
    const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                       m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                       m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if (std::abs(det) < 1e-12)
    {
      return std::nullopt;
    }
    Mat3 inverse{};
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        // Adjugate: the cofactor of (c, r).
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        inverse[r][c] = (m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]) / det;
      }
    }
    return inverse;
  }

  Vec3 Geometry::IndexToPoint(const Vec3& index) const
  {
    Vec3 p = origin;
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        p[r] += direction[r][c] * spacing[c] * index[c];
      }
    }
    return p;
  }

  bool Geometry::ContainsIndex(const Vec3& index) const
  {
    for (int a = 0; a < 3; a++)
    {
      if (!(index[a] >= -0.5 && index[a] <= size[a] - 0.5))
      {
        return false;
      }
    }
    return true;
  }

  Vec3 Geometry::PointToIndex(const Vec3& point) const
  {
    // The direction is orthonormal, so its inverse is its transpose.
    Vec3 index{{0, 0, 0}};
    for (int c = 0; c < 3; c++)
    {
      double projection = 0;
      for (int r = 0; r < 3; r++)
      {
        projection += direction[r][c] * (point[r] - origin[r]);
      }
      index[c] = projection / spacing[c];
    }
    return index;
  }

  Vec3 Geometry::AxesToLps(const Vec3& v) const
  {
    Vec3 out{{0, 0, 0}};
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        out[r] += direction[r][c] * v[c];
      }
    }
    return out;
  }

  Vec3 Geometry::LpsToAxes(const Vec3& v) const
  {
    Vec3 out{{0, 0, 0}};
    for (int c = 0; c < 3; c++)
    {
      for (int r = 0; r < 3; r++)
      {
        out[c] += direction[r][c] * v[r];
      }
    }
    return out;
  }

  bool Geometry::SameGridAs(const Geometry& other, double tolerance) const
  {
    if (size != other.size)
    {
      return false;
    }
    for (int a = 0; a < 3; a++)
    {
      if (std::abs(spacing[a] - other.spacing[a]) > tolerance ||
          std::abs(origin[a] - other.origin[a]) > tolerance)
      {
        return false;
      }
      for (int b = 0; b < 3; b++)
      {
        if (std::abs(direction[a][b] - other.direction[a][b]) > tolerance)
        {
          return false;
        }
      }
    }
    return true;
  }

  void Geometry::Validate(const char* what) const
  {
    for (int a = 0; a < 3; a++)
    {
      if (size[a] <= 0)
      {
        throw Exception(ErrorKind::BadInput, std::string(what) + ": image size must be positive");
      }
      if (!(spacing[a] > 0) || !std::isfinite(spacing[a]))
      {
        throw Exception(ErrorKind::BadInput, std::string(what) + ": voxel spacing must be positive");
      }
    }
    for (int a = 0; a < 3; a++)
    {
      for (int b = 0; b < 3; b++)
      {
        double dot = 0;
        for (int r = 0; r < 3; r++)
        {
          dot += direction[r][a] * direction[r][b];
        }
        if (std::abs(dot - (a == b ? 1.0 : 0.0)) > 1e-3)
        {
          throw Exception(ErrorKind::BadInput,
                          std::string(what) + ": direction cosines are not orthonormal");
        }
      }
    }
  }
}
