#pragma once
// The rigid mapping closest, in least squares, to a set of point pairs (Kabsch: the rotation
// from the SVD of the pairs' cross-covariance, a reflection turned into a rotation).
#include "RigidTransform.h"

#include <vector>

namespace disc
{
  namespace bench
  {
    // The transform T minimising sum |T(from[n]) - to[n]|^2; from and to have the same size.
    RigidTransform BestRigidFit(const std::vector<Vec3>& from, const std::vector<Vec3>& to);
  }
}
