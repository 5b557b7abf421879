#pragma once
// Achieved memory bandwidth of the CUDA back end's main kernels on one case, timed with CUDA
// events, against the device's datasheet peak and a measured device-to-device copy. Bytes are
// the compulsory traffic of each kernel: every input read once, every output written once.
#include "BenchCase.h"

#include <string>
#include <vector>

namespace disc
{
  namespace bench
  {
    struct KernelTiming
    {
      std::string name;
      double bytesPerVoxel = 0;  // counted as stated in KernelBandwidth.cpp
      double ms = 0;             // median of the repetitions
      double gbPerSecond = 0;
    };

    struct BandwidthReport
    {
      std::string device;
      double peakGBs = 0;       // memory clock x bus width x 2 (datasheet figure)
      double copyGBs = 0;       // cudaMemcpy device to device, read + write
      int fillPasses = 0;       // passes the fill ran on this case's first iteration
      double fillMs = 0;        // and its time, all passes
      double maskedFraction = 0;  // voxels the mask rejected there, over all voxels
      std::vector<KernelTiming> kernels;
      double iterationBytesPerVoxel = 0;  // one DISC iteration, as the kernels are split
      double iterationKernelMs = 0;       // sum of the kernels' times
      double iterationFloorMs = 0;        // iterationBytesPerVoxel x voxels / copyGBs
    };

    BandwidthReport MeasureKernels(const BenchCase& c, int repetitions);
  }
}
