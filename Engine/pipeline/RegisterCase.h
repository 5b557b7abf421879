#pragma once
// The use case, once for every caller (the Orthanc job, disc-register, disc-report): a planning
// CT, a CBCT and optionally the CT's structures in; the field, the deformed CT, the corrected
// CBCT and the structures on the CBCT out. Steps:
//   rigid pre-alignment (skipped when params.rigid.enabled is false; its metric sees the CBCT
//   field of view less a 20 mm margin, where truncation bands and shading are worst)
//   -> CT resampled onto the CBCT grid
//   -> valid mask = CBCT field of view AND CT coverage
//   -> DISC / demons on the chosen back end, on the bounding box of the valid voxels, pasted
//      back onto the whole CBCT grid
//   -> the CT resampled once through the composite mapping
//   -> the CT's structures propagated through it.
// Mapping convention (pull, LPS mm): a CBCT point x corresponds to the CT point R(x + u(x)),
// R = rigid.transform, u = registration.field.
#include "Params.h"
#include "Registration.h"
#include "RigidRegistration.h"
#include "RunContext.h"
#include "Structure.h"
#include "Volume.h"

#include <vector>

namespace disc
{
  struct CaseInput
  {
    const Image* ct = nullptr;
    const Image* cbct = nullptr;
    const std::vector<Structure>* ctStructures = nullptr;  // none: nothing to propagate
    RegistrationParams params;
    // Which of the registration's images the caller uses (the field is always there; the
    // deformed CT is resampled from the original CT and needs none of them).
    DownloadSet outputs;
  };

  struct CaseResult
  {
    RigidResult rigid;                // identity with initialization "disabled" when skipped
    RegistrationResult registration;  // on the CBCT grid; its field maps into the rigidly resampled CT
    Image deformedCt;                 // original CT sampled at R(x + u(x)) (one interpolation)
    Mask valid;                       // CBCT field of view AND CT coverage
    std::vector<Structure> structures;  // the CT's structures on the CBCT, in their order
    StageSeconds seconds;             // rigid, resample, deformable, propagation
    double totalSeconds = 0;

    // The composite mapping as one field: v(x) = R(x + u(x)) - x, CBCT grid, into the original CT.
    DisplacementField CompositeField() const;
  };

  // Throws Exception: BadParameter when input.params.Validate() does, BadInput for unusable
  // geometry or when CT and CBCT do not overlap, Device when the requested back end cannot run,
  // Cancelled once the context's flag is raised.
  CaseResult RegisterCase(const CaseInput& input, const RunContext& context);
}
