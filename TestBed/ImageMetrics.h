#pragma once
// Intensity agreement of two images on one grid, over a region (NMI: the engine's ImageSimilarity.h).
#include "ImageSimilarity.h"
#include "Volume.h"

namespace disc
{
  // Mean |a - b| (HU) over the region's voxels; NaN for an empty region.
  double MeanAbsoluteError(const Image& a, const Image& b, const Mask& region);
}
