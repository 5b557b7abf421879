#pragma once
// The CUDA back end: every step of IBackend on the device, the images of the registration
// kept in device memory from SetInputs to the downloads. Include only where DISC_HAS_CUDA.
#include "../../Geometry.h"
#include "../../Log.h"
#include "../IBackend.h"

#include <cstddef>
#include <memory>
#include <string>

namespace disc
{
  // Throws Exception(Device) when no device can be used (no driver, no device, too old).
  // `captureGraphs` replays each level's iteration as a CUDA graph (off: one launch per
  // kernel, for comparison in the benchmark); either way a batch of iterations is queued
  // without waiting.
  std::unique_ptr<IBackend> CreateCudaBackend(const LogSink& log, bool captureGraphs = true);

  // True when a CUDA device can run this build's kernels; otherwise why not.
  bool CudaDeviceUsable(std::string& reason);

  // Device memory a registration on `full` needs, all levels included (the back end checks it
  // against the free memory in SetInputs and fails with Exception(Device) when short).
  size_t CudaDeviceBytesNeeded(const Geometry& full);
}
