#include "MaskErosion.h"

#include <algorithm>
#include <vector>

namespace disc
{
  namespace
  {
    // One axis: out = 1 where the 2r+1 voxels centred on it along `axis` are all 1.
    void ErodeAlong(const Mask& in, Mask& out, int axis, int r)
    {
      const Geometry& g = in.geometry;
      const int n = g.size[axis];
      const size_t stride = axis == 0 ? 1 : axis == 1 ? static_cast<size_t>(g.size[0])
                                                      : static_cast<size_t>(g.size[0]) * g.size[1];
      const int a1 = axis == 0 ? 1 : 0;
      const int a2 = axis == 2 ? 1 : 2;
#pragma omp parallel for schedule(static)
      for (int q = 0; q < g.size[a2]; q++)
      {
        std::vector<int> prefix(n + 1);
        for (int p = 0; p < g.size[a1]; p++)
        {
          int index[3] = {0, 0, 0};
          index[a1] = p;
          index[a2] = q;
          const size_t base = g.Index(index[0], index[1], index[2]);
          for (int t = 0; t < n; t++)
          {
            prefix[t + 1] = prefix[t] + (in.voxels[base + t * stride] ? 1 : 0);
          }
          for (int t = 0; t < n; t++)
          {
            const int first = std::max(0, t - r);
            const int last = std::min(n - 1, t + r);
            const bool inside = prefix[last + 1] - prefix[first] == last - first + 1;
            out.voxels[base + t * stride] = inside ? 1 : 0;
          }
        }
      }
    }
  }

  Mask ErodeBox(const Mask& mask, const std::array<int, 3>& radius)
  {
    Mask current = mask;
    Mask next(mask.geometry, 0);
    for (int axis = 0; axis < 3; axis++)
    {
      if (radius[axis] > 0)
      {
        ErodeAlong(current, next, axis, radius[axis]);
        std::swap(current, next);
      }
    }
    return current;
  }
}
