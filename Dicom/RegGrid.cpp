#include "RegGrid.h"

#include "Exception.h"
#include "PointwiseMath.h"

#include <algorithm>
#include <cmath>

namespace disc
{
  namespace
  {
    // The three components of `field` at the fine-grid continuous index `index`.
    Vec3 SampleAxes(const DisplacementField& field, const Vec3& index)
    {
      const Geometry& g = field.geometry;
      Vec3 v{};
      for (int a = 0; a < 3; a++)
      {
        v[a] = SampleTrilinear(field.axis[a].data(), g.size[0], g.size[1], g.size[2], static_cast<float>(index[0]),
                               static_cast<float>(index[1]), static_cast<float>(index[2]));
      }
      return v;
    }
  }

  Vec3 SampleField(const DisplacementField& field, const Vec3& index)
  {
    return field.geometry.AxesToLps(SampleAxes(field, index));
  }

  Geometry CoarseVectorGrid(const Geometry& fine, double spacingMm)
  {
    if (!std::isfinite(spacingMm))
    {
      throw Exception(ErrorKind::BadParameter, "the vector grid spacing must be a finite number of mm");
    }
    Geometry grid = fine;
    for (int a = 0; a < 3; a++)
    {
      const double extent = (fine.size[a] - 1) * fine.spacing[a];
      if (spacingMm > fine.spacing[a] && fine.size[a] > 1)
      {
        grid.size[a] = static_cast<int>(std::ceil(extent / spacingMm - 1e-9)) + 1;
        grid.spacing[a] = extent / (grid.size[a] - 1);
      }
    }
    return grid;
  }

  DisplacementField ResampleField(const DisplacementField& field, const Geometry& grid)
  {
    DisplacementField coarse(grid);
    for (int k = 0; k < grid.size[2]; k++)
    {
      for (int j = 0; j < grid.size[1]; j++)
      {
        for (int i = 0; i < grid.size[0]; i++)
        {
          const Vec3 index = field.geometry.PointToIndex(grid.IndexToPoint({{double(i), double(j), double(k)}}));
          const Vec3 v = SampleAxes(field, index);
          const size_t p = grid.Index(i, j, k);
          for (int a = 0; a < 3; a++)
          {
            coarse.axis[a][p] = static_cast<float>(v[a]);
          }
        }
      }
    }
    return coarse;
  }

  InterpolationError MeasureInterpolationError(const DisplacementField& full, const DisplacementField& coarse,
                                               const Mask* region)
  {
    const Geometry& g = full.geometry;
    std::vector<float> errors;
    errors.reserve(g.VoxelCount());
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          const size_t p = g.Index(i, j, k);
          if (region != nullptr && region->voxels[p] == 0)
          {
            continue;
          }
          const Vec3 index = coarse.geometry.PointToIndex(g.IndexToPoint({{double(i), double(j), double(k)}}));
          const Vec3 c = SampleField(coarse, index);
          const Vec3 f = full.LpsAt(p);
          errors.push_back(static_cast<float>(
            std::sqrt((f[0] - c[0]) * (f[0] - c[0]) + (f[1] - c[1]) * (f[1] - c[1]) + (f[2] - c[2]) * (f[2] - c[2]))));
        }
      }
    }
    InterpolationError result;
    result.voxels = errors.size();
    if (errors.empty())
    {
      return result;
    }
    double sum = 0;
    for (float e : errors)
    {
      sum += e;
      result.max = std::max(result.max, static_cast<double>(e));
    }
    result.mean = sum / static_cast<double>(errors.size());
    const size_t rank = static_cast<size_t>(std::ceil(0.95 * static_cast<double>(errors.size()))) - 1;
    std::nth_element(errors.begin(), errors.begin() + static_cast<std::ptrdiff_t>(rank), errors.end());
    result.p95 = errors[rank];
    return result;
  }
}
