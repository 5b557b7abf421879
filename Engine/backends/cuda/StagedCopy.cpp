#include "StagedCopy.h"

#include "../cpu/CpuParallel.h"
#include "CudaCheck.h"
#include "PinnedBuffer.h"

#include <algorithm>
#include <cstring>
#include <mutex>

namespace disc
{
  namespace cuda
  {
    namespace
    {
      // Large enough that a copy is DMA-bound, small enough to pin quickly once per process;
      // a whole number of floats.
      constexpr size_t kChunkBytes = size_t(8) << 20;

      // The host side of a chunk's copy, in parts on cores of their own (up to 8): one core
      // copies about 7 GB/s, an eighth of the DMA's rate, and was the staged copy's limit. On
      // the H100 machine one image of 512x512x136 copies in 19.6 ms on one core, 6.2-7.2 ms on
      // four, 4.1-4.6 ms on eight, 3.5-3.7 ms on sixteen (its DMA takes 2.6 ms).
      void CopyInParts(unsigned char* to, const unsigned char* from, size_t bytes)
      {
        static const int parts = std::min(8, HardwareThreads());
        const size_t part = (bytes + parts - 1) / parts;
        ParallelFor(parts, parts, [&](int64_t p) {
          const size_t begin = std::min(bytes, p * part), end = std::min(bytes, begin + part);
          std::memcpy(to + begin, from + begin, end - begin);
        });
      }

      class Staging
      {
      public:
        Staging() :
          chunks_{PinnedBuffer<unsigned char>(kChunkBytes),
                  PinnedBuffer<unsigned char>(kChunkBytes)}
        {
          for (auto& event : done_)
          {
            CheckCuda(cudaEventCreateWithFlags(&event, cudaEventDisableTiming), "cudaEventCreate");
          }
        }

        ~Staging()
        {
          for (auto& event : done_)
          {
            cudaEventDestroy(event);  // may already be gone at exit: nothing to report
          }
        }

        Staging(const Staging&) = delete;
        Staging& operator=(const Staging&) = delete;

        // Chunk c goes through buffer c % 2; before a buffer is reused, the copy of the chunk
        // it held (two chunks back) has finished.
        void Download(std::vector<float>& into, const unsigned char* device, size_t bytes,
                      cudaStream_t stream)
        {
          const bool inPlace = into.size() * sizeof(float) == bytes;
          if (!inPlace)
          {
            into.clear();
            into.reserve(bytes / sizeof(float));
          }
          const size_t chunks = (bytes + kChunkBytes - 1) / kChunkBytes;
          for (size_t c = 0; c < chunks + 2; c++)
          {
            if (c >= 2 && c - 2 < chunks)
            {
              const size_t previous = c - 2;
              Wait(previous % 2);
              const unsigned char* chunk = chunks_[previous % 2].Get();
              const size_t length = Length(previous, bytes);
              if (inPlace)
              {
                CopyInParts(reinterpret_cast<unsigned char*>(into.data()) +
                              previous * kChunkBytes,
                            chunk, length);
              }
              else
              {
                const float* values = reinterpret_cast<const float*>(chunk);
                into.insert(into.end(), values, values + length / sizeof(float));
              }
            }
            if (c < chunks)
            {
              CheckCuda(cudaMemcpyAsync(chunks_[c % 2].Get(), device + c * kChunkBytes,
                                        Length(c, bytes), cudaMemcpyDeviceToHost, stream),
                        "download");
              CheckCuda(cudaEventRecord(done_[c % 2], stream), "cudaEventRecord");
            }
          }
        }

        void Upload(unsigned char* device, const unsigned char* host, size_t bytes,
                    cudaStream_t stream)
        {
          const size_t chunks = (bytes + kChunkBytes - 1) / kChunkBytes;
          for (size_t c = 0; c < chunks; c++)
          {
            if (c >= 2)
            {
              Wait(c % 2);
            }
            CopyInParts(chunks_[c % 2].Get(), host + c * kChunkBytes, Length(c, bytes));
            CheckCuda(cudaMemcpyAsync(device + c * kChunkBytes, chunks_[c % 2].Get(),
                                      Length(c, bytes), cudaMemcpyHostToDevice, stream),
                      "upload");
            CheckCuda(cudaEventRecord(done_[c % 2], stream), "cudaEventRecord");
          }
          for (size_t c = chunks > 2 ? chunks - 2 : 0; c < chunks; c++)
          {
            Wait(c % 2);  // the buffers are free for the next copy
          }
        }

        std::mutex mutex;

      private:
        static size_t Length(size_t chunk, size_t bytes)
        {
          return std::min(kChunkBytes, bytes - chunk * kChunkBytes);
        }

        void Wait(size_t buffer)
        {
          CheckCuda(cudaEventSynchronize(done_[buffer]), "staged copy");
        }

        PinnedBuffer<unsigned char> chunks_[2];
        cudaEvent_t done_[2] = {nullptr, nullptr};
      };

      Staging& ProcessStaging()
      {
        static Staging staging;  // pinned once, on the first copy
        return staging;
      }
    }

    void DownloadStaged(std::vector<float>& into, const float* device, size_t count,
                        cudaStream_t stream)
    {
      Staging& staging = ProcessStaging();
      std::lock_guard<std::mutex> lock(staging.mutex);
      staging.Download(into, reinterpret_cast<const unsigned char*>(device),
                       count * sizeof(float), stream);
    }

    void UploadStaged(void* device, const void* host, size_t bytes, cudaStream_t stream)
    {
      Staging& staging = ProcessStaging();
      std::lock_guard<std::mutex> lock(staging.mutex);
      staging.Upload(static_cast<unsigned char*>(device),
                     static_cast<const unsigned char*>(host), bytes, stream);
    }
  }
}
