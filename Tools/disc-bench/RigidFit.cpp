#include "RigidFit.h"

#include <vnl/algo/vnl_determinant.h>
#include <vnl/algo/vnl_svd.h>

namespace disc
{
  namespace bench
  {
    namespace
    {
      Vec3 Mean(const std::vector<Vec3>& points)
      {
        Vec3 mean{{0, 0, 0}};
        for (const Vec3& p : points)
        {
          for (int a = 0; a < 3; a++)
          {
            mean[a] += p[a] / points.size();
          }
        }
        return mean;
      }
    }

    RigidTransform BestRigidFit(const std::vector<Vec3>& from, const std::vector<Vec3>& to)
    {
      const Vec3 p = Mean(from), q = Mean(to);
      vnl_matrix<double> h(3, 3, 0.0);
      for (size_t n = 0; n < from.size(); n++)
      {
        for (int r = 0; r < 3; r++)
        {
          for (int c = 0; c < 3; c++)
          {
            h(r, c) += (from[n][r] - p[r]) * (to[n][c] - q[c]);
          }
        }
      }
      const vnl_svd<double> svd(h);
      const vnl_matrix<double> u = svd.U(), v = svd.V();
      vnl_matrix<double> d(3, 3, 0.0);
      d(0, 0) = d(1, 1) = 1;
      d(2, 2) = vnl_determinant(v * u.transpose()) < 0 ? -1 : 1;
      const vnl_matrix<double> rotation = v * d * u.transpose();
      RigidTransform t;
      for (int r = 0; r < 3; r++)
      {
        t.translation[r] = q[r];
        for (int c = 0; c < 3; c++)
        {
          t.matrix[r][c] = rotation(r, c);
          t.translation[r] -= rotation(r, c) * p[c];
        }
      }
      return t;
    }
  }
}
