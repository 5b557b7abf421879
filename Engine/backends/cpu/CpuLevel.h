#pragma once
// The images of one pyramid level in host memory, allocated once per level so that the
// iteration loop never allocates.
#include "../../backends/IBackend.h"

#include <array>
#include <cstdint>
#include <vector>

namespace disc
{
  enum FillState : uint8_t
  {
    FillState_Outside = 0,  // not a valid voxel: never corrected
    FillState_Known = 1,    // a and b are set
    FillState_Unknown = 2,  // masked by xi, waiting for the fill
    FillState_Candidate = 3, // unknown, already listed for the next fill pass
    FillState_JustFilled = 4 // known since the last pass (only while the next pass's list is made)
  };

  struct CpuLevel
  {
    Geometry grid;
    int shrink = 0;
    size_t voxels = 0;
    float invK = 1;  // 1 / mean squared spacing (demons normaliser)

    std::vector<float> fixed;      // S: the (shifted) CBCT
    std::vector<float> moving;     // M: the CT on the CBCT grid
    std::vector<uint8_t> valid;
    std::vector<float> field[3];   // u along the image axes, mm
    std::vector<float> warped;     // W = M(x + u)
    std::vector<float> corrected;  // S' = a S + b
    std::vector<float> a;
    std::vector<float> b;
    std::vector<float> smoothScratch;
    std::vector<float> gaussian;     // smoothing weights, built once for gaussianSigma
    double gaussianSigma = -1;

    // Patch moments: box sums of the valid mask, S and S^2 (fixed per level), M and M^2.
    std::vector<double> count;
    std::vector<double> sumS;
    std::vector<double> sumS2;
    std::vector<double> sumM;
    std::vector<double> sumM2;
    std::vector<double> boxInput;
    std::vector<double> boxScratch;
    std::array<int, 3> momentsRadius{{-1, -1, -1}};  // radius the fixed moments were built for
    bool hasCorrection = false;      // a, b and S' hold a correction

    // Weighted fill.
    std::vector<uint8_t> fillState;
    std::vector<uint32_t> unknown;     // the pass's candidates: voxels still to fill
    std::vector<uint32_t> remaining;   // the next pass's list
    std::vector<uint32_t> newlyKnown;  // voxels the last pass filled
    std::vector<uint32_t> pending;     // every voxel still unknown, in index order
    std::vector<float> newA;           // per entry of `unknown`
    std::vector<float> newB;
    std::vector<uint8_t> filled;

    IterationStats stats;
  };
}
