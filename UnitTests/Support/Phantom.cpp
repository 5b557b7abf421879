#include "Phantom.h"

#include <cmath>

namespace disc
{
  namespace
  {
    double Smoothstep(double signedDistance, double width)
    {
      return 1.0 / (1.0 + std::exp(-signedDistance / width));
    }

    // 1 inside the ellipsoid with semi-axes r around c, with a soft edge.
    double Ellipsoid(const Vec3& p, const Vec3& c, const Vec3& r)
    {
      double q = 0;
      for (int a = 0; a < 3; a++)
      {
        const double d = (p[a] - c[a]) / r[a];
        q += d * d;
      }
      const double meanRadius = (r[0] + r[1] + r[2]) / 3;
      return Smoothstep((1 - std::sqrt(q)) * meanRadius, 1.5);
    }
  }

  double PhantomValue(const Vec3& p, const Vec3& c)
  {
    auto at = [&](double x, double y, double z) { return Vec3{{c[0] + x, c[1] + y, c[2] + z}}; };
    double value = -1000 + 1000 * Ellipsoid(p, c, {{50, 38, 45}});
    value += 800 * Ellipsoid(p, at(-18, 12, -10), {{9, 7, 14}});
    value += 600 * Ellipsoid(p, at(20, -6, 15), {{6, 12, 8}});
    value -= 700 * Ellipsoid(p, at(8, 18, -20), {{10, 6, 6}});
    value += 400 * Ellipsoid(p, at(-5, -20, 25), {{14, 5, 5}});
    value -= 300 * Ellipsoid(p, at(25, 15, -5), {{5, 5, 12}});
    return value;
  }

  Image SamplePhantom(const Geometry& grid, const Vec3& centre, const RigidTransform& pose)
  {
    const RigidTransform inverse = Inverse(pose);
    Image image(grid);
    for (int k = 0; k < grid.size[2]; k++)
    {
      for (int j = 0; j < grid.size[1]; j++)
      {
        for (int i = 0; i < grid.size[0]; i++)
        {
          const Vec3 x = grid.IndexToPoint({{double(i), double(j), double(k)}});
          image.At(i, j, k) = static_cast<float>(PhantomValue(inverse.Apply(x), centre));
        }
      }
    }
    return image;
  }

  Geometry CubeGrid(int n, double spacing, const Vec3& origin, const Mat3& direction)
  {
    Geometry g;
    g.size = {{n, n, n}};
    g.spacing = {{spacing, spacing, spacing}};
    g.origin = origin;
    g.direction = direction;
    return g;
  }

  RigidTransform Rotation(const Vec3& axis, double degrees)
  {
    // Rodrigues' formula.
    const double t = degrees * M_PI / 180;
    const double c = std::cos(t);
    const double s = std::sin(t);
    const double x = axis[0], y = axis[1], z = axis[2];
    RigidTransform r;
    r.matrix = {{{{c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s}},
                 {{y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s}},
                 {{z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)}}}};
    return r;
  }

  double MaxCornerDistance(const RigidTransform& a, const RigidTransform& b, const Geometry& grid)
  {
    double worst = 0;
    for (int corner = 0; corner < 8; corner++)
    {
      const Vec3 index{{(corner & 1) ? grid.size[0] - 1.0 : 0.0, (corner & 2) ? grid.size[1] - 1.0 : 0.0,
                        (corner & 4) ? grid.size[2] - 1.0 : 0.0}};
      const Vec3 p = grid.IndexToPoint(index);
      const Vec3 pa = a.Apply(p);
      const Vec3 pb = b.Apply(p);
      worst = std::max(worst, std::sqrt((pa[0] - pb[0]) * (pa[0] - pb[0]) + (pa[1] - pb[1]) * (pa[1] - pb[1]) +
                                        (pa[2] - pb[2]) * (pa[2] - pb[2])));
    }
    return worst;
  }

  RigidTransform Inverse(const RigidTransform& t)
  {
    RigidTransform inverse;
    for (int r = 0; r < 3; r++)
    {
      for (int c = 0; c < 3; c++)
      {
        inverse.matrix[r][c] = t.matrix[c][r];
      }
    }
    for (int r = 0; r < 3; r++)
    {
      inverse.translation[r] = 0;
      for (int c = 0; c < 3; c++)
      {
        inverse.translation[r] -= inverse.matrix[r][c] * t.translation[c];
      }
    }
    return inverse;
  }
}
