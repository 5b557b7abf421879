#pragma once
// Bringing the CT onto the CBCT grid: through the rigid transform before the deformable stage,
// and through the rigid transform and the field afterwards. Linear interpolation.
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

  // The CT sampled at R(x + u(x)) for every voxel x of u's grid (the deformable field u on the
  // CBCT grid, then the rigid CBCT -> CT transform R); `outside` where that point is beyond the
  // CT. Trilinear on all cores, without the composite field or an ITK copy of it (on a
  // 512x512x134 CBCT those and ITK's resampler were most of the deformable stage's time).
  Image ResampleThroughRigidAndField(const Image& ct, const RigidTransform& rigid, const DisplacementField& u,
                                     float outside);

  // The CT sampled at x + mapping(x) for every voxel x of `grid`, with the full CBCT -> CT mapping
  // (e.g. from ComposeRigidAfterField) on a grid of its own spanning `grid` (a REG's coarse grid),
  // interpolated linearly (ITK); `outside` where that point is beyond the CT. Voxels of `grid`
  // beyond the mapping's grid are not moved.
  Image ResampleThroughField(const Image& ct, const DisplacementField& mapping, const Geometry& grid, float outside);

  // The composite mapping v(x) = R(x + u(x)) - x: deformable field u on the CBCT grid (into the
  // rigidly resampled CT), then the rigid CBCT -> CT transform R. Same grid as u.
  DisplacementField ComposeRigidAfterField(const RigidTransform& rigid, const DisplacementField& u);
}
