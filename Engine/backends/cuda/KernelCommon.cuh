#pragma once
// Device helpers shared by the kernels: launch shapes, the halt flag and block-wide sums into
// device counters.
#include "CudaCheck.h"
#include "Launchers.cuh"

#include <cuda_runtime.h>

namespace disc
{
  namespace cuda
  {
    constexpr int kThreads = 256;

    // 3-D launches: 32 x 4 x 2 threads, x fastest, so a warp reads one contiguous row.
    inline dim3 VolumeBlock()
    {
      return dim3(32, 4, 2);
    }

    // Blocks of x by y columns, each through z planes (z = the block's own depth for a block of
    // one voxel per thread), covering the volume.
    inline dim3 MarchGrid(const Extent& e, int x, int y, int z)
    {
      return dim3((e.nx + x - 1) / x, (e.ny + y - 1) / y, (e.nz + z - 1) / z);
    }

    inline dim3 VolumeGrid(const Extent& e)
    {
      const dim3 block = VolumeBlock();
      return MarchGrid(e, block.x, block.y, block.z);
    }

    // 1-D launches with a grid-stride loop, capped so small volumes do not launch idle blocks.
    inline unsigned LinearBlocks(size_t count)
    {
      const size_t blocks = (count + kThreads - 1) / kThreads;
      return static_cast<unsigned>(blocks < 4096 ? (blocks > 0 ? blocks : 1) : 4096);
    }

    // The batch's halt flag (see Launchers.cuh): uniform across the grid, so a kernel that
    // returns on it returns in every block before any barrier.
    __device__ inline bool Halted(const int* halt)
    {
      return halt != nullptr && *halt != 0;
    }

    inline int3 ToInt3(const std::array<int, 3>& v)
    {
      return make_int3(v[0], v[1], v[2]);
    }

    __device__ inline double WarpSum(double value)
    {
      for (int offset = 16; offset > 0; offset /= 2)
      {
        value += __shfl_down_sync(0xffffffffu, value, offset);
      }
      return value;
    }

    // Adds the block's sum of `value` (every thread of the block must call it) to *target.
    // `scratch` holds one double per warp of the block.
    __device__ inline void BlockAtomicAdd(double value, double* target, double* scratch)
    {
      const int threadsPerBlock = blockDim.x * blockDim.y * blockDim.z;
      const int thread = threadIdx.x + blockDim.x * (threadIdx.y + blockDim.y * threadIdx.z);
      const int lane = thread % 32, warp = thread / 32;
      value = WarpSum(value);
      if (lane == 0)
      {
        scratch[warp] = value;
      }
      __syncthreads();
      if (warp == 0)
      {
        const int warps = (threadsPerBlock + 31) / 32;
        double total = lane < warps ? scratch[lane] : 0.0;
        total = WarpSum(total);
        if (lane == 0 && total != 0.0)
        {
          atomicAdd(target, total);
        }
      }
      __syncthreads();
    }
  }
}
