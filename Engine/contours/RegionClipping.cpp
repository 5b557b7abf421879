#include "RegionClipping.h"

#include "Exception.h"

#include <cmath>

namespace disc
{
  Mask ErodeInPlane(const Mask& region)
  {
    const Geometry& g = region.geometry;
    Mask eroded(g, 0);
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          auto in = [&](int a, int b) {
            return a >= 0 && b >= 0 && a < g.size[0] && b < g.size[1] && region.At(a, b, k) != 0;
          };
          eroded.At(i, j, k) = in(i, j) && in(i - 1, j) && in(i + 1, j) && in(i, j - 1) && in(i, j + 1) ? 1 : 0;
        }
      }
    }
    return eroded;
  }

  ClipCount ClipLabel(Mask& label, const Mask& region)
  {
    if (!label.geometry.SameGridAs(region.geometry) || label.voxels.size() != region.voxels.size())
    {
      throw Exception(ErrorKind::BadInput, "the label and the region to clip it to are on different grids");
    }
    ClipCount count;
    for (size_t p = 0; p < label.voxels.size(); p++)
    {
      if (label.voxels[p] != 0)
      {
        count.before++;
        if (region.voxels[p] == 0)
        {
          label.voxels[p] = 0;
        }
        else
        {
          count.after++;
        }
      }
    }
    return count;
  }

  double ShareOfPointsOutside(const std::vector<PlanarContour>& contours, const Mask& region)
  {
    const Geometry& g = region.geometry;
    size_t points = 0;
    size_t outside = 0;
    for (const auto& contour : contours)
    {
      for (const auto& point : contour.points)
      {
        const Vec3 index = g.PointToIndex(point);
        int voxel[3];
        bool inGrid = true;
        for (int a = 0; a < 3; a++)
        {
          voxel[a] = static_cast<int>(std::lround(index[a]));
          inGrid = inGrid && voxel[a] >= 0 && voxel[a] < g.size[a];
        }
        points++;
        outside += !inGrid || region.At(voxel[0], voxel[1], voxel[2]) == 0;
      }
    }
    return points == 0 ? 0.0 : static_cast<double>(outside) / static_cast<double>(points);
  }
}
