#pragma once
// Edge maps by ITK's CannyEdgeDetectionImageFilter with fixed parameters, and the RMSE between
// two images' edge maps (ImageSimilarity.h): the method's third image metric, in the job's
// metrics and the test bed's scores.
#include "Volume.h"

namespace disc
{
  struct CannySettings
  {
    double windowLow = -1000;   // HU mapped linearly to 0..255 (clamped) before detection
    double windowHigh = 1000;
    double variance = 2.0;      // Gaussian smoothing variance, mm^2 (uses the image spacing)
    double lowerThreshold = 4;  // hysteresis thresholds on the smoothed gradient, grey levels/mm
    double upperThreshold = 10;
  };

  // 1 on edge voxels (3-D Canny on the windowed image).
  Mask CannyEdges(const Image& image, const CannySettings& settings = CannySettings());

  // sqrt(mean over the region of (E_a - E_b)^2) for the binary edge maps E; NaN for an empty
  // region.
  double EdgeRmse(const Image& a, const Image& b, const Mask& region, const CannySettings& settings = CannySettings());
}
