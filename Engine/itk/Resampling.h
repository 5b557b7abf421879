#pragma once
// Bringing the CT onto the CBCT grid: through the rigid transform before the deformable stage,
// and through the composite mapping afterwards. Linear interpolation (ITK ResampleImageFilter).
#include "RigidTransform.h"
#include "Volume.h"

namespace disc
{
  // The CT sampled at transform(x) for every voxel centre x of `grid`. Points beyond the CT
  // take the nearest CT voxel's value (no artificial edge for the deformable stage; those
  // voxels are excluded by CoverageMask anyway).
  Image ResampleRigid(const Image& ct, const Geometry& grid, const RigidTransform& transform);

  // 1 where transform(x) falls inside the CT's extent (its voxels' outer boundary).
  Mask CoverageMask(const Geometry& ct, const Geometry& grid, const RigidTransform& transform);

  // The CT sampled at x + mapping(x) for every voxel of mapping's grid (a full CBCT -> CT
  // field, e.g. from ComposeRigidAfterField); `outside` where that point is beyond the CT.
  Image ResampleThroughField(const Image& ct, const DisplacementField& mapping, float outside);

  // The same on `grid`, with the mapping on a grid of its own spanning it (a REG's coarse grid),
  // interpolated linearly: what the full-grid form gives with the mapping first resampled onto
  // `grid`, without that grid-sized field. Voxels of `grid` beyond the mapping's grid are not moved.
  Image ResampleThroughField(const Image& ct, const DisplacementField& mapping, const Geometry& grid, float outside);

  // The composite mapping v(x) = R(x + u(x)) - x: deformable field u on the CBCT grid (into the
  // rigidly resampled CT), then the rigid CBCT -> CT transform R. Same grid as u.
  DisplacementField ComposeRigidAfterField(const RigidTransform& rigid, const DisplacementField& u);
}
