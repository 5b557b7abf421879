#pragma once
// The review page's views, each one picture of one slice: what GET /disc/review/{id}/slice
// answers as PNG. No Orthanc here (ReviewApi parses the query and encodes).
//
//   ct, ct-structures            the CT on its own grid (with its structures' outlines)
//   cbct, corrected, rigid, deformed        on the CBCT grid (rigid / deformed: the CT through
//                                           the rigid transform / the composite mapping)
//   checker-rigid, checker-deformed         CBCT tiles (the one at the top left) and CT tiles
//   blend-rigid, blend-deformed             (1 - blend) CBCT + blend CT
//   diff-rigid, diff-deformed, diff-corrected   CT - CBCT / corrected - CBCT, +-range HU
//   field                        the CBCT with the displacement's magnitude (colour, full scale
//                                at the largest in the field of view) and arrows every `step`
//                                pixels, drawn ArrowScale times their length
//   jacobian                     the CBCT with det J (blue < 1 < red, log2 scale), det J <= 0 black
//   cbct-structures              the CBCT with the propagated outlines and the field of view's
//                                boundary (yellow)
#include "ReviewVolumes.h"
#include "SliceRendering.h"

#include <string>
#include <vector>

namespace disc
{
  struct ViewRequest
  {
    std::string view = "cbct";
    Plane plane = Plane::Axial;
    int index = 0;
    Window window;
    int tile = 32;          // checkerboard, pixels
    double blend = 0.5;     // blend weight of the CT
    double range = 300;     // difference at full colour, HU
    int step = 16;          // arrow spacing, pixels
  };

  extern const Rgb kFieldOfViewColour;

  const std::vector<std::string>& ViewNames();

  // True when the view is drawn on the CT's grid (else the CBCT's).
  bool OnCtGrid(const std::string& view);

  // The field view's arrow magnification on a plane: the largest displacement in the field of
  // view becomes 0.8 `step` pixels long, never shorter than it is (at least 1).
  double ArrowScale(const ReviewVolumes& volumes, Plane plane, int step);

  // Throws Exception(BadRequest) for an unknown view or a slice outside the grid.
  RgbPicture RenderView(const ReviewVolumes& volumes, const ViewRequest& request);
}
