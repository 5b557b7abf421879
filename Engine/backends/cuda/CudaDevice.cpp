// Finding a usable device, creating the back end on it, and the memory it will need.
#include "CudaBackend.h"

#include "../../Exception.h"
#include "../../Pyramid.h"
#include "CudaBackendImpl.h"
#include "CudaCheck.h"
#include "Launchers.cuh"

#include <cuda_runtime_api.h>

namespace disc
{
  namespace
  {
    constexpr int kMinimumMajor = 9;  // the kernels are built for sm_90 (and its PTX)
    constexpr size_t kReserveBytes = size_t(64) << 20;  // fill counters, CUB scratch, slack

    bool FindDevice(cudaDeviceProp& properties, std::string& reason)
    {
      int count = 0;
      const cudaError_t status = cudaGetDeviceCount(&count);
      if (status != cudaSuccess)
      {
        reason = std::string("no usable CUDA driver or device (") + cudaGetErrorString(status) +
                 ")";
        cudaGetLastError();  // clear the sticky error so a later call does not see it
        return false;
      }
      if (count == 0)
      {
        reason = "no CUDA device";
        return false;
      }
      int device = 0;
      if (cudaGetDevice(&device) != cudaSuccess ||
          cudaGetDeviceProperties(&properties, device) != cudaSuccess)
      {
        reason = "cannot query the CUDA device";
        cudaGetLastError();
        return false;
      }
      if (properties.major < kMinimumMajor)
      {
        reason = std::string(properties.name) + " has compute capability " +
                 std::to_string(properties.major) + "." + std::to_string(properties.minor) +
                 "; this build needs " + std::to_string(kMinimumMajor) + ".0 or newer";
        return false;
      }
      // Creating the context here finds a device that is busy (exclusive mode) or broken.
      const cudaError_t context = cudaFree(nullptr);
      if (context != cudaSuccess)
      {
        reason = std::string(properties.name) + " cannot be used: " +
                 cudaGetErrorString(context);
        cudaGetLastError();
        return false;
      }
      return true;
    }
  }

  bool CudaDeviceUsable(std::string& reason)
  {
    cudaDeviceProp properties{};
    if (!FindDevice(properties, reason))
    {
      return false;
    }
    reason = std::string(properties.name) + ", compute capability " +
             std::to_string(properties.major) + "." + std::to_string(properties.minor) + ", " +
             std::to_string(properties.totalGlobalMem >> 20) + " MiB";
    return true;
  }

  size_t CudaDeviceBytesNeeded(const Geometry& full)
  {
    const size_t n = full.VoxelCount();
    const size_t coarse = LevelGeometry(full, 2).VoxelCount();
    // Full resolution: fixed, moving (4 + 4) and valid (1); per iteration: warped, corrected,
    // a, b (4 x 4), fill state (2), the fill's list (4) and two sets of three field slots
    // (6 x 4): 55 bytes a voxel, and the fill's three bit masks. Coarse level: fixed, moving
    // and valid (9) per coarse voxel.
    const cuda::Extent extent{full.size[0], full.size[1], full.size[2]};
    return n * (9 + 16 + 2 + 4 + 24) + 3 * cuda::FillMaskWords(extent) * sizeof(uint32_t) +
           coarse * 9 + kReserveBytes;
  }

  std::unique_ptr<IBackend> CreateCudaBackend(const LogSink& log, bool captureGraphs)
  {
    cudaDeviceProp properties{};
    std::string reason;
    if (!FindDevice(properties, reason))
    {
      throw Exception(ErrorKind::Device, "CUDA back end unavailable: " + reason);
    }
    auto backend = std::make_unique<CudaBackend>(log, captureGraphs);
    if (log)
    {
      log(LogLevel::Info, std::string("CUDA back end on ") + properties.name + " (" +
                            std::to_string(properties.multiProcessorCount) +
                            " multiprocessors, " +
                            std::to_string(properties.totalGlobalMem >> 20) + " MiB)");
    }
    return backend;
  }
}
