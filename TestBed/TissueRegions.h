#pragma once
// Where a field error lives: the body voxels of the CBCT grid split by what surrounds them in
// the treatment anatomy, so a report can tell bone from soft tissue, air interfaces and the edge
// of the CBCT's field of view.
#include "Volume.h"

#include <string>
#include <vector>

namespace disc
{
  struct TissueRegion
  {
    std::string name;
    Mask mask;
  };

  struct TissueThresholds
  {
    double airHu = -400;     // below: air (lung, airway, bowel gas, outside the body)
    double boneHu = 200;     // above: bone
    double interfaceMm = 3;  // "air interface": within this of an air voxel (along each axis)
    double fovEdgeMm = 10;   // "FOV edge": inside the field of view, within this of its border
  };

  // A partition of `body`, first match wins: "outside FOV", "FOV edge", "air interface"
  // (air voxels included), "bone", "soft tissue". Distances are per axis (a box neighbourhood).
  std::vector<TissueRegion> TissueRegions(const Image& primary, const Mask& body, const Mask& fov,
                                          const TissueThresholds& thresholds = TissueThresholds());

  // 1 where `mask` has a set voxel within `radius` voxels along each axis (box dilation).
  Mask DilateBox(const Mask& mask, const std::array<int, 3>& radius);
}
