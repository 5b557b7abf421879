#include "ImageSimilarity.h"

#include "Exception.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace disc
{
  namespace
  {
    void RequireSameGrid(const Geometry& a, const Geometry& b, const Geometry& region, const char* what)
    {
      if (!a.SameGridAs(b) || !a.SameGridAs(region))
      {
        throw Exception(ErrorKind::BadInput, std::string(what) + ": the images and the region are not on the same grid");
      }
    }

    double Entropy(const std::vector<double>& p)
    {
      double h = 0;
      for (double v : p)
      {
        h -= v > 0 ? v * std::log(v) : 0;
      }
      return h;
    }
  }

  double NormalisedMutualInformation(const Image& a, const Image& b, const Mask& region, const NmiSettings& s)
  {
    RequireSameGrid(a.geometry, b.geometry, region.geometry, "NMI");
    if (s.bins < 2 || !(s.high > s.low))
    {
      throw Exception(ErrorKind::BadParameter, "NMI: needs at least 2 bins and a non-empty HU range");
    }
    auto bin = [&](float value) {
      const int index = static_cast<int>(std::floor((value - s.low) / (s.high - s.low) * s.bins));
      return std::min(s.bins - 1, std::max(0, index));
    };
    std::vector<double> joint(static_cast<size_t>(s.bins) * s.bins, 0.0);
    double count = 0;
    for (size_t v = 0; v < a.voxels.size(); v++)
    {
      if (region.voxels[v])
      {
        joint[static_cast<size_t>(bin(a.voxels[v])) * s.bins + bin(b.voxels[v])] += 1;
        count++;
      }
    }
    if (count == 0)
    {
      return NAN;
    }
    std::vector<double> pa(s.bins, 0.0), pb(s.bins, 0.0);
    for (int i = 0; i < s.bins; i++)
    {
      for (int j = 0; j < s.bins; j++)
      {
        double& p = joint[static_cast<size_t>(i) * s.bins + j];
        p /= count;
        pa[i] += p;
        pb[j] += p;
      }
    }
    const double ha = Entropy(pa), hb = Entropy(pb);
    if (ha + hb <= 0)
    {
      return NAN;
    }
    return 2 * (ha + hb - Entropy(joint)) / (ha + hb);
  }

  double EdgeMapRmse(const Mask& edgesA, const Mask& edgesB, const Mask& region)
  {
    RequireSameGrid(edgesA.geometry, edgesB.geometry, region.geometry, "edge RMSE");
    size_t differ = 0, count = 0;
    for (size_t v = 0; v < region.voxels.size(); v++)
    {
      if (region.voxels[v])
      {
        differ += (edgesA.voxels[v] != 0) != (edgesB.voxels[v] != 0);
        count++;
      }
    }
    return count ? std::sqrt(static_cast<double>(differ) / count) : NAN;
  }
}
