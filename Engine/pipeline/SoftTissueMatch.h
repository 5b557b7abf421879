#pragma once
// Whether the rigid stage's result or the alignment the CBCT arrived with (its coordinates in the
// shared frame: the set-up that was treated) matches the CBCT's soft tissue better. The rigid
// stage's mutual information is led by bone, but organs move against the spine (the real
// pancreas pair: vertebrae 15 mm apart as delivered, bowel and stomach aligned), and a smooth
// deformable field cannot bring back organs that a bone alignment moved away.
//
// The measure is local normalised cross-correlation on a grid of about 3 mm (in-plane blocks of the
// CBCT), in windows of radius 5 mm in-plane and 4 mm along the slices rounded to whole voxels
// (13-16 mm and 9-13 mm wide on the cases measured; the CBCT's shading, smooth over centimetres,
// drops out of a window), averaged over the region's points whose window
// holds no CT bone under either transform and, of those, the half with the most CBCT structure.
// Both transforms are scored on the same points.
#include "RigidTransform.h"
#include "Volume.h"

#include <cmath>
#include <cstddef>

namespace disc
{
  struct SoftTissueComparison
  {
    double delivered = NAN;  // mean local correlation with the CT where the coordinates put it
    double rigid = NAN;      // the same through the rigid transform
    size_t points = 0;       // the points both were scored on
  };

  // `region`: on the CBCT grid, where to look (the rigid metric's part of the field of view);
  // `rigid`: CBCT point -> CT point. No points (no soft tissue both transforms cover) gives NaN.
  SoftTissueComparison CompareSoftTissueMatch(const Image& ct, const Image& cbct, const Mask& region,
                                              const RigidTransform& rigid);
}
