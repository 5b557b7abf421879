#pragma once
// Volumes reduced in-plane by f x f blocks (slices kept), for measures that need not see every
// voxel of a wide slice: the last incomplete row and column are dropped, and each block's centre
// is the new voxel's.
#include "Volume.h"

#include <optional>

#include <array>

namespace disc
{
  // The grid of whole f[0] x f[1] x f[2] blocks, each new voxel centred on its block (the rigid
  // stage's pyramid uses it along all three axes).
  Geometry BlockGeometry(const Geometry& geometry, const std::array<int, 3>& f);
  Geometry InPlaneBlockGeometry(const Geometry& geometry, int f);

  // The mean of each block; with `padding`, a block touching a padding voxel is padding, so a
  // field of view keeps its edge.
  Image InPlaneBlockMeans(const Image& image, int f, std::optional<float> padding = std::nullopt);

  // A block is set where all of its voxels are.
  Mask InPlaneBlocksAllSet(const Mask& mask, int f);
}
