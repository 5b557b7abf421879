#pragma once
// What the review page shows of one registration, built once from the objects Orthanc holds
// (the CT, the CBCT, the corrected CBCT, the REG and the two RTSTRUCTs) and kept in memory
// while it is reviewed (ReviewCache). Images are kept as int16 (HU), which halves their memory
// (a 512x512x134 CBCT: 70 MB each); the field stays on the REG's coarse grid and is sampled per
// slice. No Orthanc here: ReviewApi downloads and decodes, this file computes.
#include "IndexBox.h"
#include "RegReader.h"
#include "SliceRendering.h"
#include "Structure.h"
#include "Volume.h"

#include <cmath>
#include <string>
#include <vector>

namespace disc
{
  using DisplayVolume = Volume<int16_t>;

  // One structure as a mask on a grid, cropped to its bounding box (structures are small next to
  // the image); an empty box means no voxel.
  struct StructureMask
  {
    std::string name;
    Rgb colour{{255, 0, 0}};
    bool empty = true;
    IndexBox box;
    Mask mask;        // the box's voxels
    double volumeCc = 0;

    // The structure on slice `index` of `plane` of `grid` (the grid it was rasterized on).
    Slice<uint8_t> SliceOf(const Geometry& grid, Plane plane, int index) const;
  };

  struct ReviewInputs
  {
    const Image* ct = nullptr;
    const Image* cbct = nullptr;
    const Image* correctedCbct = nullptr;                   // on the CBCT grid
    const DeformableRegistrationContents* registration = nullptr;  // CBCT -> CT
    const std::vector<Structure>* ctStructures = nullptr;    // may be null
    const std::vector<Structure>* cbctStructures = nullptr;  // the propagated ones; may be null
    double cbctPaddingValue = NAN;  // the registration's parameter (NaN: the CBCT's minimum)
  };

  struct ReviewVolumes
  {
    DisplayVolume ct;          // the CT on its own grid
    DisplayVolume cbct;        // these four on the CBCT grid
    DisplayVolume corrected;
    DisplayVolume rigidCt;     // the CT through the rigid transform only
    DisplayVolume deformedCt;  // the CT through the composite mapping
    Mask fieldOfView;          // of the CBCT
    DisplacementField field;   // u on the REG grid, along its axes (mm)
    Image jacobian;            // det(I + grad u) on the REG grid
    double maxDisplacementMm = 0;  // over the REG grid's nodes in the field of view
    double minJacobian = NAN;      // these two over the same nodes
    double shareFolded = NAN;      // det J <= 0
    std::vector<StructureMask> ctStructures;    // on the CT grid
    std::vector<StructureMask> cbctStructures;  // on the CBCT grid

    size_t Bytes() const;  // memory held, for the log
  };

  // Throws Exception(BadInput) when the corrected CBCT is not on the CBCT grid.
  ReviewVolumes BuildReviewVolumes(const ReviewInputs& inputs);

  // Samples of the field on slice `index` of `plane` of the CBCT grid: the displacement along
  // the slice's x and y (pixels) and its magnitude (mm, all three components).
  struct FieldSlice
  {
    Slice<float> dx;
    Slice<float> dy;
    Slice<float> magnitude;
  };
  FieldSlice SampleFieldSlice(const ReviewVolumes& volumes, Plane plane, int index);

  // det J on slice `index` of `plane` of the CBCT grid (trilinear from the REG grid).
  Slice<float> SampleJacobianSlice(const ReviewVolumes& volumes, Plane plane, int index);
}
