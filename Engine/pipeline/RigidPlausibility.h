#pragma once
// How far the rigid stage moved the CBCT, measured the way a physicist reads a couch shift: the
// displacement of one point, the centre of the CBCT's field of view (the region imaged, near
// the isocentre), from where the coordinates alone put it. The coordinates allow two readings,
// the two geometric starts the rigid stage tries: CT and CBCT share a frame (the identity), or
// their frames are far apart and the CBCT's field of view sits on the CT's grid centre (a CBCT
// exported with its own origin 81 mm or 2 m away). The correction is measured from the nearer
// of the two, so an offset between frames costs nothing, while a start chosen from the image
// content (the body centroids) does not hide what the content asked for: a set-up error
// (millimetres to a few centimetres) is plausible, 10 cm more means other anatomy or a failed
// optimisation.
#include "RigidRegistration.h"
#include "Volume.h"

#include <string>

namespace disc
{
  struct RigidCorrection
  {
    std::string reference;    // "identity" or "centres": the nearer geometric start
    Vec3 startTranslation{};  // of that start (CBCT point -> CT point, no rotation)
    double distanceMm = 0;    // |R(c) - (c + startTranslation)|, c the field-of-view centre
  };

  // `fieldOfView` is the CBCT mask the rigid stage was given (the centre of its bounding box is
  // what the "centres" start puts on the CT's grid centre). A disabled stage corrects nothing.
  RigidCorrection MeasureRigidCorrection(const RigidResult& rigid, const Image& ct, const Image& cbct,
                                         const Mask& fieldOfView);
}
