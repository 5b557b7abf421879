#pragma once
// The CBCT's shading (scatter, cupping, beam hardening: smooth HU errors of up to a few hundred
// HU across the field of view) flattened before the deformable stage. The published method
// removes one global offset, dHU, and derives its mask threshold HU0 = 2|dHU| from it; a
// shading that varies by more than HU0 across the body then decides the mask |I_m - I_s| > HU0
// by position rather than by mismatch. Here the smooth part of CT - CBCT over soft tissue is
// estimated and its variation around its mean is added to the CBCT, so the global offset, and
// with it dHU and HU0, stays as published.
#include "Volume.h"

namespace disc
{
  // `fixed` (the CBCT) plus S - mean(S) inside `valid` (unchanged outside), where S is the
  // normalised Gaussian (sigmaMm) of moving - fixed over the valid voxels whose CT value is
  // soft tissue and whose difference is near the smooth estimate (two passes, so misaligned
  // edges and gas do not pull it). sigmaMm <= 0 returns `fixed` unchanged.
  Image FlattenShading(const Image& fixed, const Image& moving, const Mask& valid, double sigmaMm);
}
