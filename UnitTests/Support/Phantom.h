#pragma once
// A small analytic phantom for the ITK-layer tests: an ellipsoidal body (0 HU in air at
// -1000) holding bright and dark blobs placed asymmetrically, so that a rigid pose is
// determined. Smooth edges keep the metric differentiable.
#include "RigidTransform.h"
#include "Volume.h"

namespace disc
{
  // The phantom's value at a point of its own frame (LPS mm, centred on `centre`).
  double PhantomValue(const Vec3& point, const Vec3& centre);

  // The phantom sampled on `grid` at pose^-1(x): the volume a scanner would see when the
  // phantom is moved by `pose` (pose maps phantom points to grid points).
  Image SamplePhantom(const Geometry& grid, const Vec3& centre, const RigidTransform& pose);

  // A cube grid of n^3 voxels with the given spacing, origin and direction.
  Geometry CubeGrid(int n, double spacing, const Vec3& origin, const Mat3& direction);

  // Rotation by `degrees` about the unit `axis`, as a transform with zero translation.
  RigidTransform Rotation(const Vec3& axis, double degrees);

  // The largest distance between where two transforms map the corners of `grid`.
  double MaxCornerDistance(const RigidTransform& a, const RigidTransform& b, const Geometry& grid);

  RigidTransform Inverse(const RigidTransform& t);
}
