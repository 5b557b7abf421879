#include "IndexBox.h"

#include <algorithm>
#include <vector>

namespace disc
{
  IndexBox BoundingBox(const Mask& mask)
  {
    // Each slice's box from the first and last set voxel of its rows, slices in parallel.
    const Geometry& g = mask.geometry;
    std::vector<IndexBox> slices(static_cast<size_t>(g.size[2]));
#pragma omp parallel for schedule(static)
    for (int k = 0; k < g.size[2]; k++)
    {
      IndexBox& box = slices[k];
      box.first = {{g.size[0], g.size[1], k}};
      box.last = {{-1, -1, -1}};
      for (int j = 0; j < g.size[1]; j++)
      {
        const uint8_t* row = &mask.voxels[g.Index(0, j, k)];
        int first = 0, last = g.size[0] - 1;
        while (first <= last && !row[first])
        {
          first++;
        }
        if (first > last)
        {
          continue;
        }
        while (!row[last])
        {
          last--;
        }
        box.first[0] = std::min(box.first[0], first);
        box.last[0] = std::max(box.last[0], last);
        box.first[1] = std::min(box.first[1], j);
        box.last[1] = j;
        box.last[2] = k;
      }
    }
    IndexBox box;
    box.first = g.size;
    box.last = {{-1, -1, -1}};
    for (const IndexBox& slice : slices)
    {
      if (slice.last[2] < 0)
      {
        continue;
      }
      for (int a = 0; a < 3; a++)
      {
        box.first[a] = std::min(box.first[a], slice.first[a]);
        box.last[a] = std::max(box.last[a], slice.last[a]);
      }
    }
    return box.last[0] < 0 ? WholeBox(g) : box;
  }

  IndexBox WholeBox(const Geometry& geometry)
  {
    return {{{0, 0, 0}}, {{geometry.size[0] - 1, geometry.size[1] - 1, geometry.size[2] - 1}}};
  }

  Geometry BoxGeometry(const Geometry& geometry, const IndexBox& box)
  {
    Geometry g = geometry;
    g.origin = geometry.IndexToPoint({{double(box.first[0]), double(box.first[1]), double(box.first[2])}});
    for (int a = 0; a < 3; a++)
    {
      g.size[a] = box.last[a] - box.first[a] + 1;
    }
    return g;
  }

  template <typename T>
  Volume<T> Crop(const Volume<T>& volume, const IndexBox& box)
  {
    const Geometry g = BoxGeometry(volume.geometry, box);
    Volume<T> out(g);
#pragma omp parallel for schedule(static)
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        const T* row = &volume.voxels[volume.geometry.Index(box.first[0], j + box.first[1], k + box.first[2])];
        std::copy(row, row + g.size[0], &out.voxels[g.Index(0, j, k)]);
      }
    }
    return out;
  }

  template Image Crop(const Image&, const IndexBox&);
  template Mask Crop(const Mask&, const IndexBox&);

  IndexBox Grown(const IndexBox& box, int margin, const Geometry& geometry)
  {
    IndexBox out;
    for (int a = 0; a < 3; a++)
    {
      out.first[a] = std::max(0, box.first[a] - margin);
      out.last[a] = std::min(geometry.size[a] - 1, box.last[a] + margin);
    }
    return out;
  }

  template <typename T>
  void Paste(const Volume<T>& part, const IndexBox& box, Volume<T>& whole)
  {
    const Geometry& g = part.geometry;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        const T* row = &part.voxels[g.Index(0, j, k)];
        T* target = &whole.voxels[whole.geometry.Index(box.first[0], j + box.first[1], k + box.first[2])];
        std::copy(row, row + g.size[0], target);
      }
    }
  }

  template void Paste(const Image&, const IndexBox&, Image&);
}
