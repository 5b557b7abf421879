#include "ImageMetrics.h"

#include "Exception.h"

#include <cmath>

namespace disc
{
  namespace
  {
    void RequireSameGrid(const Image& a, const Image& b, const Mask& region)
    {
      if (!a.geometry.SameGridAs(b.geometry) || !a.geometry.SameGridAs(region.geometry))
      {
        throw Exception(ErrorKind::BadInput, "image metrics: the images and the region are not on the same grid");
      }
    }
  }

  double MeanAbsoluteError(const Image& a, const Image& b, const Mask& region)
  {
    RequireSameGrid(a, b, region);
    double sum = 0;
    size_t count = 0;
    for (size_t v = 0; v < a.voxels.size(); v++)
    {
      if (region.voxels[v])
      {
        sum += std::abs(static_cast<double>(a.voxels[v]) - b.voxels[v]);
        count++;
      }
    }
    return count ? sum / count : NAN;
  }
}
