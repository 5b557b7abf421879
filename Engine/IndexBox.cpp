#include "IndexBox.h"

#include <algorithm>

namespace disc
{
  IndexBox BoundingBox(const Mask& mask)
  {
    const Geometry& g = mask.geometry;
    IndexBox box;
    box.first = g.size;
    box.last = {{-1, -1, -1}};
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          if (mask.At(i, j, k))
          {
            const int index[3] = {i, j, k};
            for (int a = 0; a < 3; a++)
            {
              box.first[a] = std::min(box.first[a], index[a]);
              box.last[a] = std::max(box.last[a], index[a]);
            }
          }
        }
      }
    }
    if (box.last[0] < 0)
    {
      return {{{0, 0, 0}}, {{g.size[0] - 1, g.size[1] - 1, g.size[2] - 1}}};
    }
    return box;
  }

  template <typename T>
  Volume<T> Crop(const Volume<T>& volume, const IndexBox& box)
  {
    Geometry g = volume.geometry;
    g.origin = volume.geometry.IndexToPoint({{double(box.first[0]), double(box.first[1]), double(box.first[2])}});
    for (int a = 0; a < 3; a++)
    {
      g.size[a] = box.last[a] - box.first[a] + 1;
    }
    Volume<T> out(g);
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          out.At(i, j, k) = volume.At(i + box.first[0], j + box.first[1], k + box.first[2]);
        }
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
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          whole.At(i + box.first[0], j + box.first[1], k + box.first[2]) = part.At(i, j, k);
        }
      }
    }
  }

  template void Paste(const Image&, const IndexBox&, Image&);
}
