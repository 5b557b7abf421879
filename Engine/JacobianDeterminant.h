#pragma once
// The Jacobian determinant of a displacement field's mapping x -> x + u(x): where it is <= 0 the
// mapping folds (voxels swap order); below / above 1 it shrinks / expands. Used by the review
// page's Jacobian view and by the test bed's field metrics.
#include "Volume.h"

namespace disc
{
  // det(I + grad u) at every voxel of the field's grid, components and derivatives along the
  // image axes (mm / mm), central differences, one-sided at the grid's border.
  Image JacobianDeterminantMap(const DisplacementField& field);
}
