#pragma once
// Plain summaries of a volume used to prepare the rigid registration.
#include "IndexBox.h"

#include <array>

namespace disc
{
  // The intensities at the quantiles low <= high (0..1) over the voxels of `box` of `image` set in
  // `mask` (on the box's grid; all of them when null), from a regular subsample of at most about
  // a million voxels.
  std::array<float, 2> IntensityQuantiles(const Image& image, const IndexBox& box, const Mask* mask, double low,
                                          double high);

  // Centroid (LPS) of the voxels of `box` of `image` set in `mask` (as above) weighted by
  // clamp(I - low, 0, high - low): air and padding weigh nothing, bone no more than dense tissue.
  Vec3 WeightedCentroid(const Image& image, const IndexBox& box, const Mask* mask, float low, float high);

  // The LPS point at the centre of the grid's extent.
  Vec3 GridCentre(const Geometry& geometry);

  // A copy with intensities clamped to [low, high].
  Image Clamped(const Image& image, float low, float high);
}
