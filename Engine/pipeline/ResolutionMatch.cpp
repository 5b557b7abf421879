#include "ResolutionMatch.h"

#include "GaussianKernel.h"
#include "backends/cpu/CpuParallel.h"
#include "backends/cpu/CpuSeparable.h"

#include <algorithm>

namespace disc
{
  Image MatchCbctResolution(const Image& ct, double sigmaMm)
  {
    Image blurred = ct;
    if (sigmaMm <= 0)
    {
      return blurred;
    }
    const int threads = HardwareThreads();
    Image scratch = ct;
    for (int axis = 0; axis < 3; axis++)
    {
      const double sigmaVoxels = sigmaMm / ct.geometry.spacing[axis];
      if (sigmaVoxels < 0.1 || ct.geometry.size[axis] < 2)
      {
        continue;
      }
      ConvolveAlongAxis(blurred.voxels.data(), scratch.voxels.data(), ct.geometry.size, axis,
                        GaussianKernel(sigmaVoxels), threads);
      std::swap(blurred.voxels, scratch.voxels);
    }
    return blurred;
  }
}
