#include "ImageStatistics.h"

#include "Exception.h"

#include <algorithm>
#include <vector>

namespace disc
{
  std::array<float, 2> IntensityQuantiles(const Image& image, const Mask* mask, double low, double high)
  {
    const size_t count = image.voxels.size();
    const size_t stride = std::max<size_t>(1, count / 1000000);
    std::vector<float> sample;
    sample.reserve(count / stride + 1);
    for (size_t i = 0; i < count; i += stride)
    {
      if (!mask || mask->voxels[i])
      {
        sample.push_back(image.voxels[i]);
      }
    }
    if (sample.empty())
    {
      throw Exception(ErrorKind::BadInput, "no voxel of the image lies inside its mask");
    }
    const size_t k0 = static_cast<size_t>(low * static_cast<double>(sample.size() - 1));
    const size_t k1 = static_cast<size_t>(high * static_cast<double>(sample.size() - 1));
    std::nth_element(sample.begin(), sample.begin() + k0, sample.end());
    const float lower = sample[k0];
    // Everything after k0 is at least `lower`: the higher quantile lies among those.
    std::nth_element(sample.begin() + k0, sample.begin() + k1, sample.end());
    return {{lower, sample[k1]}};
  }

  Vec3 WeightedCentroid(const Image& image, const Mask* mask, float low, float high)
  {
    const Geometry& g = image.geometry;
    double sum = 0;
    Vec3 index{{0, 0, 0}};
    for (int k = 0; k < g.size[2]; k++)
    {
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          const size_t n = g.Index(i, j, k);
          if (mask && !mask->voxels[n])
          {
            continue;
          }
          const double w = std::clamp(image.voxels[n] - low, 0.0f, high - low);
          sum += w;
          index[0] += w * i;
          index[1] += w * j;
          index[2] += w * k;
        }
      }
    }
    if (!(sum > 0))
    {
      return GridCentre(g);
    }
    for (double& c : index)
    {
      c /= sum;
    }
    return g.IndexToPoint(index);
  }

  Vec3 GridCentre(const Geometry& geometry)
  {
    return geometry.IndexToPoint({{(geometry.size[0] - 1) / 2.0, (geometry.size[1] - 1) / 2.0,
                                   (geometry.size[2] - 1) / 2.0}});
  }

  Image Clamped(const Image& image, float low, float high)
  {
    Image out = image;
    for (float& v : out.voxels)
    {
      v = std::clamp(v, low, high);
    }
    return out;
  }
}
