#include "RigidPlausibility.h"

#include "ImageStatistics.h"
#include "IndexBox.h"

#include <cmath>

namespace disc
{
  namespace
  {
    Vec3 BoxCentre(const Geometry& geometry, const IndexBox& box)
    {
      return geometry.IndexToPoint({{(box.first[0] + box.last[0]) / 2.0, (box.first[1] + box.last[1]) / 2.0,
                                     (box.first[2] + box.last[2]) / 2.0}});
    }

    double Distance(const Vec3& a, const Vec3& b)
    {
      return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    }
  }

  RigidCorrection MeasureRigidCorrection(const RigidResult& rigid, const Image& ct, const Image& cbct,
                                         const Mask& fieldOfView)
  {
    RigidCorrection correction;
    correction.reference = "identity";
    if (rigid.initialization == "disabled")
    {
      return correction;
    }
    const Vec3 centre = BoxCentre(cbct.geometry, BoundingBox(fieldOfView));
    const Vec3 moved = rigid.transform.Apply(centre);
    const Vec3 ctCentre = GridCentre(ct.geometry);
    correction.distanceMm = Distance(moved, centre);
    const double fromCentres = Distance(moved, ctCentre);
    if (fromCentres < correction.distanceMm)
    {
      correction.reference = "centres";
      correction.startTranslation = {{ctCentre[0] - centre[0], ctCentre[1] - centre[1], ctCentre[2] - centre[2]}};
      correction.distanceMm = fromCentres;
    }
    return correction;
  }
}
