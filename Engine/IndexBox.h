#pragma once
// Boxes of voxel indices: the bounding box of a mask, and volumes cropped to a box and pasted
// back, each voxel keeping its LPS position (the deformable stage runs on the box of the valid
// voxels only).
#include "Volume.h"

#include <array>

namespace disc
{
  // The smallest index box [first, last] holding every voxel of `mask` (all of it when empty).
  struct IndexBox
  {
    std::array<int, 3> first{{0, 0, 0}};
    std::array<int, 3> last{{0, 0, 0}};
  };
  IndexBox BoundingBox(const Mask& mask);
  // The box of every voxel of `geometry`.
  IndexBox WholeBox(const Geometry& geometry);
  // The grid of the voxels of `box`, each at its LPS position.
  Geometry BoxGeometry(const Geometry& geometry, const IndexBox& box);
  // `box` grown by `margin` voxels on every side, within `geometry`.
  IndexBox Grown(const IndexBox& box, int margin, const Geometry& geometry);

  // The voxels of `box`, with the geometry that keeps each at its LPS position.
  template <typename T>
  Volume<T> Crop(const Volume<T>& volume, const IndexBox& box);

  // Writes `part` (cropped from `whole` with `box`) back into `whole`.
  template <typename T>
  void Paste(const Volume<T>& part, const IndexBox& box, Volume<T>& whole);
}
