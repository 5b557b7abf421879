#pragma once
// Keeping propagated structures where the CBCT has an image. A CBCT reconstructs a cylinder of
// ~26 cm over a slab of slices; planning structures (lungs, bowel) reach beyond it, and contours
// there would be drawn on padding: a reviewer cannot check them and a planning system would take
// them for anatomy seen on the day.
#include "Structure.h"
#include "Volume.h"

#include <vector>

namespace disc
{
  // The voxels of `region` whose four in-plane neighbours are in `region` too (voxels on the
  // slice border keep their outside neighbours out). Contours re-extracted from a label inside this
  // mask run between a voxel and one of its four neighbours (ContourExtraction.h), so the voxel
  // nearest every contour point is in `region`.
  Mask ErodeInPlane(const Mask& region);

  // Zeroes the voxels of `label` outside `region` (same grid); returns how many were non-zero
  // before and after, for the share of the volume kept.
  struct ClipCount
  {
    size_t before = 0;
    size_t after = 0;
  };
  ClipCount ClipLabel(Mask& label, const Mask& region);

  // The share (0..1) of the contours' points whose nearest voxel of region.geometry is outside
  // `region` or beyond the grid (0 without points).
  double ShareOfPointsOutside(const std::vector<PlanarContour>& contours, const Mask& region);
}
