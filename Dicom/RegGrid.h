#pragma once
// The vector grid of a Deformable Spatial Registration, coarser than the CBCT grid it comes from.
// A 512x512x134 CBCT grid holds 35 million vectors (420 MB as float32); PS3.3 A.39.2.1 makes the
// grid's resolution independent of the images, so the engine's field is resampled (trilinear)
// onto a grid of at most `spacingMm` per axis that spans the same first and last voxel centres:
// every CBCT voxel lies inside it and a reader never extrapolates. Standard library only.
#include "Volume.h"

namespace disc
{
  // The default of "RegGridSpacing" (mm), chosen by measurement: see README.md, "The REG".
  constexpr double kDefaultVectorGridSpacingMm = 4.0;

  // Same origin and directions as `fine`; along each axis whose voxel spacing is below
  // `spacingMm`, the fewest nodes whose spacing does not exceed it over the same extent; other
  // axes (and spacingMm <= 0) keep the fine grid's nodes. Throws disc::Exception(BadParameter)
  // for a non-finite spacing.
  Geometry CoarseVectorGrid(const Geometry& fine, double spacingMm);

  // `field` at the continuous index `index` of its grid, trilinear, in LPS mm.
  Vec3 SampleField(const DisplacementField& field, const Vec3& index);

  // `field` sampled by trilinear interpolation at the nodes of `grid` (which lie within its extent).
  DisplacementField ResampleField(const DisplacementField& field, const Geometry& grid);

  struct InterpolationError
  {
    double mean = 0;  // mm, over the voxels compared
    double p95 = 0;
    double max = 0;
    size_t voxels = 0;
  };

  // |full(x) - coarse(x)| at every voxel centre x of full.geometry where `region` is non-zero
  // (no region: all), coarse(x) by trilinear interpolation (PS3.3 C.20.3.1.2 leaves it to the
  // reader; trilinear is what most do).
  InterpolationError MeasureInterpolationError(const DisplacementField& full, const DisplacementField& coarse,
                                               const Mask* region = nullptr);
}
