#include "JacobianDeterminant.h"

#include <algorithm>

namespace disc
{
  Image JacobianDeterminantMap(const DisplacementField& field)
  {
    const Geometry& g = field.geometry;
    Image det(g, 1.0f);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          // J[r][c] = delta + d u_r / d x_c.
          double J[3][3];
          const int ijk[3] = {i, j, k};
          for (int c = 0; c < 3; c++)
          {
            int lo[3] = {i, j, k}, hi[3] = {i, j, k};
            lo[c] = std::max(0, ijk[c] - 1);
            hi[c] = std::min(g.size[c] - 1, ijk[c] + 1);
            const double span = (hi[c] - lo[c]) * g.spacing[c];
            const size_t a = g.Index(lo[0], lo[1], lo[2]), b = g.Index(hi[0], hi[1], hi[2]);
            for (int r = 0; r < 3; r++)
            {
              const double derivative = span > 0 ? (field.axis[r][b] - field.axis[r][a]) / span : 0.0;
              J[r][c] = (r == c ? 1.0 : 0.0) + derivative;
            }
          }
          det.At(i, j, k) = static_cast<float>(J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                                               J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                                               J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]));
        }
      }
    }
    return det;
  }
}
