#pragma once
// Copies between device memory and pageable host memory (the engine's std::vector images)
// through page-locked chunks that every back end of the process reuses: the DMA of one chunk
// overlaps the host copy of the other, and no copy pins page-locked memory of its own.
#include <cuda_runtime_api.h>

#include <cstddef>
#include <vector>

namespace disc
{
  namespace cuda
  {
    // Replaces the contents of `into` with `count` floats from `device`: in place when it holds
    // `count` already, else appended chunk by chunk into memory reserved for them (so the host
    // writes each page once: no zero fill before the copy). Returns when `into` holds the
    // data; work queued on `stream` before it comes first.
    void DownloadStaged(std::vector<float>& into, const float* device, size_t count,
                        cudaStream_t stream);
    // Returns when `host` may be changed or freed.
    void UploadStaged(void* device, const void* host, size_t bytes, cudaStream_t stream);
  }
}
