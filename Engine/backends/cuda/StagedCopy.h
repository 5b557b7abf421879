#pragma once
// Copies between device memory and pageable host memory (the engine's std::vector images)
// through page-locked chunks that every back end of the process reuses: the DMA of one chunk
// overlaps the host copy of the other, and no download pins or allocates anything.
#include <cuda_runtime_api.h>

#include <cstddef>

namespace disc
{
  namespace cuda
  {
    // Both return when `host` may be used (download: holds the data; upload: may be freed);
    // work queued on `stream` before them is ordered before the copy.
    void DownloadStaged(void* host, const void* device, size_t bytes, cudaStream_t stream);
    void UploadStaged(void* device, const void* host, size_t bytes, cudaStream_t stream);
  }
}
