#pragma once
// The CT as the deformable stage's forces see it, blurred to the CBCT's resolution: an FDK
// reconstruction spreads every edge over a few millimetres, so a sharp CT edge and the CBCT's
// blurred one disagree on both sides of it, and the demons force pushes across the edge where
// the two only differ in sharpness. The deformed CT of the result is still resampled from the
// original CT.
#include "Volume.h"

namespace disc
{
  // `ct` convolved with a separable Gaussian of `sigmaMm` along each axis (the CT's own
  // spacing sets the kernel per axis; an axis whose sigma is below a tenth of a voxel is left
  // alone). sigmaMm <= 0 returns the CT unchanged.
  Image MatchCbctResolution(const Image& ct, double sigmaMm);
}
