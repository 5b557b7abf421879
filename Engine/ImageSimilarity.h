#pragma once
// How alike two images on one grid are over a region: normalised mutual information of their
// intensities, and the RMSE between their edge maps (the edge detection itself is ITK's Canny,
// Engine/itk/CannyEdges.h). Used by the job's metrics (before / after the deformable stage) and
// by the test bed's scores.
#include "Volume.h"

namespace disc
{
  struct NmiSettings
  {
    double low = -1000;   // HU range of the joint histogram; values outside are clamped into it
    double high = 1000;
    int bins = 64;
  };

  // Normalised mutual information 2 I(A;B) / (H(A) + H(B)) from the joint histogram over the
  // region (1 for identical images, 0 for independent ones). NaN for an empty region or when both
  // images are constant there. Throws Exception(BadInput) when the grids differ.
  double NormalisedMutualInformation(const Image& a, const Image& b, const Mask& region,
                                     const NmiSettings& settings = NmiSettings());

  // sqrt(mean over the region of (E_a - E_b)^2) for binary edge maps E (any non-zero is an
  // edge): the share of the region's voxels where exactly one map has an edge, square-rooted.
  // NaN for an empty region. Throws Exception(BadInput) when the grids differ.
  double EdgeMapRmse(const Mask& edgesA, const Mask& edgesB, const Mask& region);
}
