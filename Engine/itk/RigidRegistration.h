#pragma once
// Rigid pre-alignment of the CT (moving) to the CBCT (fixed) with ITK: a versor rigid transform,
// Mattes mutual information and a multi-resolution schedule (shrink 2^(levels-1) .. 1).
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
    double metricValue = 0;              // final Mattes MI (negative: lower is better)
    std::vector<int> iterationsPerLevel; // coarsest level first
    double seconds = 0;
  };

  // `fixedMask` (optional, on the fixed grid) limits the metric to the CBCT's field of view.
  // The optimisation (gradient descent with a line search, steps of at most a voxel of each
  // level) starts from the best, by the metric on the coarsest grid, of three candidates: the
  // identity (images already share a frame), the alignment of the intensity-weighted body
  // centroids, and of the grid centres (frames far apart); then of translations up to +-20 mm
  // around it (set-up errors beyond the descent's capture range). Each level samples
  // params.samplingFraction of its voxels, but at least 20000 inside the mask where it can.
  // Reports Stage::Rigid; throws Exception(Cancelled) once the context's flag is raised.
  RigidResult RegisterRigid(const Image& fixed, const Mask* fixedMask, const Image& moving,
                            const RigidParams& params, const RunContext& context);
}
