#pragma once
// CT structure -> CBCT structure: rasterise the CT contours on the CT's voxel lattice (around the
// structure, also where contours lie beyond the CT series' slices), pull the label onto the CBCT
// grid through x -> R(x + u(x)) (LabelWarp.h), clip it to the CBCT's image region when one is
// given (RegionClipping.h), re-contour on the CBCT's slices.
#include "LabelWarp.h"
#include "Structure.h"

#include <vector>

namespace disc
{
  struct PropagationOptions
  {
    LabelWarpMethod method = LabelWarpMethod::SignedDistance;
    double minimumAreaMm2 = 1.0;  // drop re-extracted specks smaller than this
    // Where the propagated label is kept: ErodeInPlane (RegionClipping.h) of the CBCT voxels that
    // hold image (its reconstructed field of view, on field.geometry), so no contour point lies on
    // padding or beyond the CBCT's slices; computed once for all structures. Null: no clipping.
    const Mask* clipRegion = nullptr;
  };

  // What the propagation kept of a structure, in CBCT voxels.
  struct PropagationReport
  {
    size_t voxelsPropagated = 0;  // the label on the CBCT grid before clipping
    size_t voxelsKept = 0;        // after clipping (equal without imageRegion)

    // Share of the propagated volume kept (1 when nothing was propagated).
    double ShareKept() const
    {
      return voxelsPropagated == 0 ? 1.0 : static_cast<double>(voxelsKept) / static_cast<double>(voxelsPropagated);
    }
  };

  // Same number, name, colour and interpreted type as `ctStructure`, generation algorithm
  // AUTOMATIC; contours on field.geometry's slices. A structure that lands entirely outside the
  // CBCT grid (or its image region) comes back with no contours. `report`, when given, is filled.
  Structure PropagateStructure(const Structure& ctStructure, const Geometry& ctGrid,
                               const DisplacementField& field, const RigidTransform& cbctToCt,
                               const PropagationOptions& options = PropagationOptions(),
                               PropagationReport* report = nullptr);
}
