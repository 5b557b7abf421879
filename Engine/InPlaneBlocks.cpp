#include "InPlaneBlocks.h"

namespace disc
{
  namespace
  {
    // Calls reduce(i, j, k, visit) for each block, visit(v) over the block's voxel values.
    template <typename T, typename Out, typename Reduce>
    void ForEachBlock(const Volume<T>& in, int f, Volume<Out>& out, Reduce reduce)
    {
      const Geometry& g = out.geometry;
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
          {
            out.At(i, j, k) = reduce([&](auto visit) {
              for (int b = 0; b < f; b++)
                for (int a = 0; a < f; a++)
                  visit(in.At(i * f + a, j * f + b, k));
            });
          }
    }
  }

  Geometry BlockGeometry(const Geometry& geometry, const std::array<int, 3>& f)
  {
    Geometry out = geometry;
    for (int a = 0; a < 3; a++)
    {
      out.size[a] = geometry.size[a] / f[a];
      out.spacing[a] *= f[a];
    }
    out.origin = geometry.IndexToPoint({{0.5 * (f[0] - 1), 0.5 * (f[1] - 1), 0.5 * (f[2] - 1)}});
    return out;
  }

  Geometry InPlaneBlockGeometry(const Geometry& geometry, int f)
  {
    return BlockGeometry(geometry, {{f, f, 1}});
  }

  Image InPlaneBlockMeans(const Image& image, int f, std::optional<float> padding)
  {
    Image out(InPlaneBlockGeometry(image.geometry, f));
    ForEachBlock(image, f, out, [&](auto block) {
      double sum = 0;
      bool padded = false;
      block([&](float v) {
        sum += v;
        padded = padded || (padding && v == *padding);
      });
      return padded ? *padding : static_cast<float>(sum / (f * f));
    });
    return out;
  }

  Mask InPlaneBlocksAllSet(const Mask& mask, int f)
  {
    Mask out(InPlaneBlockGeometry(mask.geometry, f));
    ForEachBlock(mask, f, out, [](auto block) {
      bool all = true;
      block([&](uint8_t v) { all = all && v != 0; });
      return static_cast<uint8_t>(all);
    });
    return out;
  }
}
