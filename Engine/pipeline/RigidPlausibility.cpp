#include "RigidPlausibility.h"

#include "Exception.h"
#include "ImageStatistics.h"
#include "IndexBox.h"

#include <cmath>

namespace disc
{
  namespace
  {
    // The quantile window of the body centroids, as the rigid stage weighs its voxels.
    constexpr double kLowQuantile = 0.005;
    constexpr double kHighQuantile = 0.995;

    Vec3 Minus(const Vec3& a, const Vec3& b)
    {
      return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
    }

    Vec3 BoxCentre(const Geometry& geometry, const IndexBox& box)
    {
      return geometry.IndexToPoint({{(box.first[0] + box.last[0]) / 2.0, (box.first[1] + box.last[1]) / 2.0,
                                     (box.first[2] + box.last[2]) / 2.0}});
    }
  }

  RigidCorrection MeasureRigidCorrection(const RigidResult& rigid, const Image& ct, const Image& cbct,
                                         const Mask& metricMask)
  {
    RigidCorrection correction;
    if (rigid.initialization == "disabled")
    {
      return correction;
    }
    const IndexBox box = BoundingBox(metricMask);
    const Vec3 centre = BoxCentre(cbct.geometry, box);
    if (rigid.initialization == "centres")
    {
      correction.startTranslation = Minus(GridCentre(ct.geometry), centre);
    }
    else if (rigid.initialization == "centroids")
    {
      const auto ctWindow = IntensityQuantiles(ct, nullptr, kLowQuantile, kHighQuantile);
      const auto cbctWindow = IntensityQuantiles(cbct, &metricMask, kLowQuantile, kHighQuantile);
      correction.startTranslation = Minus(WeightedCentroid(ct, nullptr, ctWindow[0], ctWindow[1]),
                                          WeightedCentroid(cbct, &metricMask, cbctWindow[0], cbctWindow[1]));
    }
    else if (rigid.initialization != "identity")
    {
      throw Exception(ErrorKind::Internal, "unknown rigid initialization \"" + rigid.initialization + "\"");
    }
    const Vec3 moved = rigid.transform.Apply(centre);
    double squared = 0;
    for (int a = 0; a < 3; a++)
    {
      const double d = moved[a] - (centre[a] + correction.startTranslation[a]);
      squared += d * d;
    }
    correction.distanceMm = std::sqrt(squared);
    return correction;
  }
}
