#pragma once
// Volumes reduced in-plane by f x f blocks (slices kept), for measures that need not see every
// voxel of a wide slice: the last incomplete row and column are dropped, and each block's centre
// is the new voxel's.
#include "Volume.h"

#include <optional>

namespace disc
{
  Geometry InPlaneBlockGeometry(const Geometry& geometry, int f);

  // The mean of each block; with `padding`, a block touching a padding voxel is padding, so a
  // field of view keeps its edge.
  Image InPlaneBlockMeans(const Image& image, int f, std::optional<float> padding = std::nullopt);

  // A block is set where all of its voxels are.
  Mask InPlaneBlocksAllSet(const Mask& mask, int f);
}
