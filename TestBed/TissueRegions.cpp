#include "TissueRegions.h"

#include <cmath>

namespace disc
{
  namespace
  {
    // One axis of the box dilation: out(v) = 1 when a set voxel lies within r along `axis`.
    Mask DilateAxis(const Mask& in, int axis, int r)
    {
      const auto& size = in.geometry.size;
      Mask out(in.geometry, 0);
      const size_t stride = axis == 0 ? 1 : axis == 1 ? size[0] : static_cast<size_t>(size[0]) * size[1];
      const int n = size[axis];
      const int lines = static_cast<int>(in.voxels.size() / n);
      for (int line = 0; line < lines; line++)
      {
        // The first voxel of the line: lines run over the two other axes.
        size_t first;
        if (axis == 0)
        {
          first = static_cast<size_t>(line) * size[0];
        }
        else if (axis == 1)
        {
          first = static_cast<size_t>(line / size[0]) * size[0] * size[1] + line % size[0];
        }
        else
        {
          first = static_cast<size_t>(line);
        }
        int lastSet = -1000000;  // most recent set voxel at or before i
        int nextSet = -1;        // first set voxel at or after i
        auto findNext = [&](int from) {
          for (int t = from; t < n; t++)
          {
            if (in.voxels[first + t * stride])
            {
              return t;
            }
          }
          return 1000000;
        };
        nextSet = findNext(0);
        for (int i = 0; i < n; i++)
        {
          if (nextSet < i)
          {
            nextSet = findNext(i);
          }
          if (in.voxels[first + i * stride])
          {
            lastSet = i;
          }
          out.voxels[first + i * stride] = (i - lastSet <= r || nextSet - i <= r) ? 1 : 0;
        }
      }
      return out;
    }

    std::array<int, 3> RadiusVoxels(const Geometry& g, double mm)
    {
      return {{static_cast<int>(std::floor(mm / g.spacing[0])), static_cast<int>(std::floor(mm / g.spacing[1])),
               static_cast<int>(std::floor(mm / g.spacing[2]))}};
    }
  }

  Mask DilateBox(const Mask& mask, const std::array<int, 3>& radius)
  {
    Mask out = mask;
    for (int axis = 0; axis < 3; axis++)
    {
      if (radius[axis] > 0)
      {
        out = DilateAxis(out, axis, radius[axis]);
      }
    }
    return out;
  }

  std::vector<TissueRegion> TissueRegions(const Image& primary, const Mask& body, const Mask& fov,
                                          const TissueThresholds& t)
  {
    const Geometry& g = primary.geometry;
    Mask outsideFov(g, 0), air(g, 0);
    for (size_t v = 0; v < outsideFov.voxels.size(); v++)
    {
      outsideFov.voxels[v] = !fov.voxels[v];
      air.voxels[v] = primary.voxels[v] < t.airHu;
    }
    const Mask nearFovBorder = DilateBox(outsideFov, RadiusVoxels(g, t.fovEdgeMm));
    const Mask nearAir = DilateBox(air, RadiusVoxels(g, t.interfaceMm));
    std::vector<TissueRegion> regions;
    for (const char* name : {"outside FOV", "FOV edge", "air interface", "bone", "soft tissue"})
    {
      regions.push_back({name, Mask(g, 0)});
    }
    for (size_t v = 0; v < body.voxels.size(); v++)
    {
      if (!body.voxels[v])
      {
        continue;
      }
      const int r = !fov.voxels[v] ? 0 : nearFovBorder.voxels[v] ? 1 : nearAir.voxels[v] ? 2
                                                                   : primary.voxels[v] > t.boneHu ? 3 : 4;
      regions[r].mask.voxels[v] = 1;
    }
    return regions;
  }
}
