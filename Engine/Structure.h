#pragma once
// A delineated structure as RTSTRUCT holds it: closed planar polygons in patient LPS mm, plus the
// ROI's identity. Standard library only, so the DICOM layer and the engine share it.
#include "Geometry.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace disc
{
  // One closed polygon; the last point connects back to the first (not repeated).
  struct PlanarContour
  {
    std::vector<Vec3> points;
  };

  struct Structure
  {
    int number = 0;                              // ROI Number
    std::string name;                            // ROI Name
    std::array<uint8_t, 3> color{{255, 0, 0}};   // ROI Display Color (RGB)
    std::string interpretedType;                 // RT ROI Interpreted Type, e.g. ORGAN, PTV; may be empty
    std::string generationAlgorithm = "AUTOMATIC";  // ROI Generation Algorithm: AUTOMATIC, SEMIAUTOMATIC, MANUAL
    // Contours of the structure; several on one plane combine by the even-odd rule (holes).
    std::vector<PlanarContour> contours;
  };
}
