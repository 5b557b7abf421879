#pragma once
// Rigid pre-alignment of the CT (moving) to the CBCT (fixed) with ITK: a versor rigid transform,
// Mattes mutual information, coarse to fine: by default on block-averaged copies of both images
// (spacings 2^(levels-1) .. 1 x Rigid.FinestSpacingMm, a fixed sample budget per level); with
// Rigid.Pyramid off, ITK's multi-resolution method on the full images (shrink 2^(levels-1) .. 1).
#include "Params.h"
#include "RigidTransform.h"
#include "RunContext.h"
#include "Volume.h"

#include <string>
#include <vector>

namespace disc
{
  struct RigidResult
  {
    RigidTransform transform;            // CBCT point -> CT point, LPS mm
    std::string initialization;          // the starting point chosen: "identity", "centroids", "centres"
                                         // (the pipeline: "delivered" when it kept the delivered alignment)
    double metricValue = 0;              // final Mattes MI (negative: lower is better)
    std::vector<int> iterationsPerLevel; // coarsest level first
    double seconds = 0;
  };

  // `fixedMask` (optional, on the fixed grid) limits the metric to the CBCT's field of view.
  // Either optimisation (pyramid: steps of half a level's spacing, halved on overshoot; full
  // resolution: a line search, steps of at most a voxel) starts from the best, by the metric on
  // the coarsest level, of three candidates: the identity (images already share a frame), the
  // alignment of the intensity-weighted body centroids, and of the grid centres (frames far
  // apart); then of translations up to +-20 mm around it (set-up errors beyond the descent's
  // capture range). Without the pyramid each level samples params.samplingFraction of its
  // voxels, but at least 20000 inside the mask where it can.
  // Reports Stage::Rigid; throws Exception(Cancelled) once the context's flag is raised.
  RigidResult RegisterRigid(const Image& fixed, const Mask* fixedMask, const Image& moving,
                            const RigidParams& params, const RunContext& context);
}
