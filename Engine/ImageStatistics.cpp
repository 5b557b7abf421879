#include "ImageStatistics.h"

#include "Exception.h"

#include <algorithm>
#include <vector>

namespace disc
{
  std::array<float, 2> IntensityQuantiles(const Image& image, const IndexBox& box, const Mask* mask, double low,
                                          double high)
  {
    const Geometry grid = BoxGeometry(image.geometry, box);
    const size_t count = grid.VoxelCount();
    const size_t stride = std::max<size_t>(1, count / 1000000);
    const size_t row = static_cast<size_t>(grid.size[0]), slice = row * grid.size[1];
    std::vector<float> sample;
    sample.reserve(count / stride + 1);
    for (size_t v = 0; v < count; v += stride)
    {
      if (!mask || mask->voxels[v])
      {
        const int i = static_cast<int>(v % row), j = static_cast<int>(v / row % grid.size[1]);
        const int k = static_cast<int>(v / slice);
        sample.push_back(image.At(i + box.first[0], j + box.first[1], k + box.first[2]));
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

  Vec3 WeightedCentroid(const Image& image, const IndexBox& box, const Mask* mask, float low, float high)
  {
    // Sums per slice, slices in parallel, added in slice order: the same centroid on any number
    // of threads.
    const Geometry grid = BoxGeometry(image.geometry, box);
    std::vector<std::array<double, 4>> slices(static_cast<size_t>(grid.size[2]));  // w, w i, w j, w k
#pragma omp parallel for schedule(static)
    for (int k = 0; k < grid.size[2]; k++)
    {
      std::array<double, 4> sums{{0, 0, 0, 0}};
      size_t n = grid.Index(0, 0, k);  // on the box's grid
      for (int j = 0; j < grid.size[1]; j++)
      {
        const float* row = &image.voxels[image.geometry.Index(box.first[0], j + box.first[1], k + box.first[2])];
        for (int i = 0; i < grid.size[0]; i++, n++)
        {
          if (mask && !mask->voxels[n])
          {
            continue;
          }
          const double w = std::clamp(row[i] - low, 0.0f, high - low);
          sums[0] += w;
          sums[1] += w * i;
          sums[2] += w * j;
          sums[3] += w * k;
        }
      }
      slices[k] = sums;
    }
    std::array<double, 4> total{{0, 0, 0, 0}};
    for (const auto& sums : slices)
    {
      for (int c = 0; c < 4; c++)
      {
        total[c] += sums[c];
      }
    }
    if (!(total[0] > 0))
    {
      return GridCentre(grid);
    }
    return grid.IndexToPoint({{total[1] / total[0], total[2] / total[0], total[3] / total[0]}});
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
