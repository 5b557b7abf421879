#pragma once
// Bringing a CT-grid label map onto the CBCT grid through the composite mapping of a registration:
// the CBCT point x (a voxel centre of the field's grid) samples the CT label at R(x + u(x)), where
// u is the engine's pull-convention field and R the rigid CBCT -> CT transform.
#include "Volume.h"
#include "RigidTransform.h"

namespace disc
{
  enum class LabelWarpMethod
  {
    Nearest,        // the label of the nearest CT voxel
    SignedDistance  // trilinear interpolation of the CT label's signed distance, inside where < 0
  };

  // `ctLabel` is non-zero inside. The result lies on field.geometry; points mapped beyond the CT
  // grid are outside (0).
  Mask WarpLabel(const Mask& ctLabel, const DisplacementField& field, const RigidTransform& cbctToCt,
                 LabelWarpMethod method = LabelWarpMethod::SignedDistance);
}
