#pragma once
// The use case, once for every caller (the Orthanc job, disc-register, disc-report): a planning
// CT, a CBCT and optionally the CT's structures in; the field, the deformed CT, the corrected
// CBCT and the structures on the CBCT out. Steps:
//   rigid pre-alignment (skipped when params.rigid.enabled is false; its metric sees the CBCT
//   field of view less a 20 mm margin, where truncation bands and shading are worst); in a shared
//   frame, discarded for the delivered alignment when that matches the soft tissue better
//   (Rigid.KeepDelivered, SoftTissueMatch.h)
//   -> CT resampled onto the CBCT grid
//   -> valid mask = CBCT field of view AND CT coverage
//   -> DISC / demons on the chosen back end, on the bounding box of the valid voxels, pasted
//      back onto the whole CBCT grid
//   -> the CT resampled once through the composite mapping
//   -> the CT's structures propagated through it, kept where the CBCT has an image (its field of
//      view and slab: no contour on padding).
// Mapping convention (pull, LPS mm): a CBCT point x corresponds to the CT point R(x + u(x)),
// R = rigid.transform, u = registration.field.
#include "Params.h"
#include "Registration.h"
#include "RigidRegistration.h"
#include "RunContext.h"
#include "SoftTissueMatch.h"
#include "Structure.h"
#include "StructurePropagation.h"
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
    RigidResult rigid;                // identity with initialization "disabled" when skipped, "delivered" when
                                      // the delivered alignment was kept
    SoftTissueComparison softTissue;  // the rigid result against the delivered alignment (points 0: not compared)
    RegistrationResult registration;  // on the CBCT grid; its field maps into the rigidly resampled CT
    Image deformedCt;                 // original CT sampled at R(x + u(x)) (one interpolation)
    Mask valid;                       // CBCT field of view AND CT coverage
    std::vector<Structure> structures;  // the CT's structures on the CBCT, in their order
    std::vector<PropagationReport> propagation;  // per structure: the share kept in the field of view
    StageSeconds seconds;             // rigid, resample, deformable, propagation
    double totalSeconds = 0;

    // The composite mapping as one field: v(x) = R(x + u(x)) - x, CBCT grid, into the original CT.
    DisplacementField CompositeField() const;
  };

  // The part of the CBCT field of view the rigid metric sees (the margins above).
  Mask RigidMetricMask(const Mask& fov);

  // Throws Exception: BadParameter when input.params.Validate() does; BadInput for unusable
  // geometry, a flat image, an implausible rigid result (beyond
  // Plausibility.MaxRigidCorrection, RigidPlausibility.h) or a CT covering less than
  // Plausibility.MinimumOverlap of the CBCT's field of view; Device when the requested back end
  // cannot run; Cancelled once the context's flag is raised.
  CaseResult RegisterCase(const CaseInput& input, const RunContext& context);
}
