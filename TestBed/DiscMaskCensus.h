#pragma once
// Why DISC's mask xi (eq. 7) rejects a voxel, recomputed from a registration's end state with the
// engine's own per-voxel formulas (PointwiseMath.h): the patch is degenerate, the deformed CT and
// the CBCT differ by more than HU0, or a leaves [a_min, a_max]. The engine does not return its
// mask, so this is the mask of the final field (the last iteration's, up to the last update).
#include "Volume.h"

#include <array>
#include <cstddef>

namespace disc
{
  enum MaskReason : uint8_t
  {
    MaskReason_Degenerate = 1,      // too few valid voxels or a flat CBCT patch: no a
    MaskReason_HuDifference = 2,    // |Im - Is| > HU0
    MaskReason_AOutOfRange = 4,     // a < a_min or a > a_max (only where a exists)
    MaskReason_NotValid = 8         // outside the valid region: not part of the mask's domain
  };

  // Per voxel, the OR of the reasons (0 = kept). `fixed`: the CBCT after the global HU shift;
  // `warped`: the CT deformed onto it; `valid`: the registration's valid mask.
  Volume<uint8_t> DiscMaskReasons(const Image& fixed, const Image& warped, const Mask& valid,
                                  const std::array<int, 3>& patchRadius, double hu0, double aMin, double aMax);

  struct MaskCensus
  {
    size_t valid = 0;         // voxels of the region inside the valid mask
    size_t masked = 0;        // rejected for any reason
    size_t degenerate = 0;    // each reason counted on its own (they overlap)
    size_t huDifference = 0;
    size_t aOutOfRange = 0;
    size_t onlyHuDifference = 0;  // rejected for that reason alone
    size_t onlyAOutOfRange = 0;
  };

  // Counts over `region` (pass the valid mask itself for all of it).
  MaskCensus CountMaskReasons(const Volume<uint8_t>& reasons, const Mask& region);
}
