#pragma once
// Erosion of a mask by a box, in O(voxels) (prefix counts along each axis). Beyond the grid
// counts as inside the mask: only borders with masked-out voxels recede.
#include "Volume.h"

#include <array>

namespace disc
{
  // A voxel stays 1 when every voxel within `radius` (voxels, per axis) is 1.
  Mask ErodeBox(const Mask& mask, const std::array<int, 3>& radius);
}
