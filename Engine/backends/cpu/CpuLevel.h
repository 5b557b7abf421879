#pragma once
// The images of one pyramid level in host memory, allocated once per level so that the
// iteration loop never allocates.
#include "../../backends/IBackend.h"
#include "BitVolume.h"

#include <array>
#include <cstdint>
#include <vector>

namespace disc
{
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

    // Weighted fill: the voxels by their state and the pass's frontier, as sets and a list.
    BitVolume known;     // valid, with a and b set
    BitVolume unknown;   // masked by xi, waiting for the fill
    BitVolume frontier;  // unknown, with a known voxel in T
    BitVolume dilationScratch;
    std::vector<uint32_t> frontierList;  // in index order

    IterationStats stats;
  };
}
