#pragma once
// How far the rigid stage moved the CBCT, measured the way a physicist reads a couch shift:
// the displacement of one point, the centre of the CBCT's field of view (the region imaged,
// near the isocentre), between where the rigid stage's starting alignment put it and where its
// result puts it. The start is what the stage chose (RigidResult::initialization): the identity
// when CT and CBCT already share a frame, else the alignment of the grid centres or of the
// body centroids (frames far apart, e.g. a CBCT exported with its own origin 81 mm or 2 m
// away). So an offset between frames costs nothing, and what is bounded is the correction the
// image content asked for beyond it: a set-up error (millimetres to a few centimetres) is
// plausible, a correction of 10 cm or more means other anatomy or a failed optimisation.
#include "RigidRegistration.h"
#include "Volume.h"

namespace disc
{
  struct RigidCorrection
  {
    Vec3 startTranslation{};  // of the chosen start (CBCT point -> CT point, no rotation)
    double distanceMm = 0;    // |R(c) - (c + startTranslation)|, c the field-of-view centre
  };

  // `metricMask` is the CBCT mask the rigid stage was given (its bounding box is the grid whose
  // centre the "centres" start aligns). A disabled stage ("disabled") corrects nothing.
  RigidCorrection MeasureRigidCorrection(const RigidResult& rigid, const Image& ct, const Image& cbct,
                                         const Mask& metricMask);
}
