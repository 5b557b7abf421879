// Pyramid levels on the device: block averages of the full-resolution images (as
// CpuPyramid.cpp: the fixed mean over the block's valid voxels, the moving mean over all) and
// the coarser level's field resampled trilinearly onto the finer grid.
#include "../../PointwiseMath.h"
#include "KernelCommon.cuh"

namespace disc
{
  namespace cuda
  {
    namespace
    {
      __global__ void DownsampleKernel(const float* fullFixed, const float* fullMoving,
                                       const uint8_t* fullValid, Extent full, int s,
                                       float* fixed, float* moving, uint8_t* valid, Extent e,
                                       double* validCount)
      {
        __shared__ double scratch[256 / 32];
        const int ci = blockIdx.x * blockDim.x + threadIdx.x;
        const int cj = blockIdx.y * blockDim.y + threadIdx.y;
        const int ck = blockIdx.z * blockDim.z + threadIdx.z;
        double isValid = 0;
        if (ci < e.nx && cj < e.ny && ck < e.nz)
        {
          double fixedValid = 0, fixedAll = 0, movingSum = 0;
          int validVoxels = 0, blockVoxels = 0;
          for (int k = ck * s; k < min((ck + 1) * s, full.nz); k++)
          {
            for (int j = cj * s; j < min(cj * s + s, full.ny); j++)
            {
              for (int i = ci * s; i < min(ci * s + s, full.nx); i++)
              {
                const size_t index = (static_cast<size_t>(k) * full.ny + j) * full.nx + i;
                fixedAll += fullFixed[index];
                movingSum += fullMoving[index];
                blockVoxels++;
                if (fullValid[index])
                {
                  fixedValid += fullFixed[index];
                  validVoxels++;
                }
              }
            }
          }
          const size_t target = (static_cast<size_t>(ck) * e.ny + cj) * e.nx + ci;
          fixed[target] = static_cast<float>(validVoxels > 0 ? fixedValid / validVoxels
                                                             : fixedAll / blockVoxels);
          moving[target] = static_cast<float>(movingSum / blockVoxels);
          const bool ok = CoarseVoxelValid(validVoxels, blockVoxels);
          valid[target] = ok ? 1 : 0;
          isValid = ok ? 1 : 0;
        }
        BlockAtomicAdd(isValid, validCount, scratch);
      }

      __global__ void CountValidKernel(const uint8_t* valid, size_t count, double* validCount)
      {
        __shared__ double scratch[kThreads / 32];
        double n = 0;
        for (size_t v = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x; v < count;
             v += static_cast<size_t>(gridDim.x) * blockDim.x)
        {
          n += valid[v] ? 1 : 0;
        }
        BlockAtomicAdd(n, validCount, scratch);
      }

      __global__ void UpsampleFieldKernel(FieldPair field, Extent coarse, int coarseShrink,
                                          Extent fine, int fineShrink)
      {
        const int i = blockIdx.x * blockDim.x + threadIdx.x;
        const int j = blockIdx.y * blockDim.y + threadIdx.y;
        const int k = blockIdx.z * blockDim.z + threadIdx.z;
        if (i >= fine.nx || j >= fine.ny || k >= fine.nz)
        {
          return;
        }
        const float x = CoarseCoordinate(i, fineShrink, coarseShrink);
        const float y = CoarseCoordinate(j, fineShrink, coarseShrink);
        const float z = CoarseCoordinate(k, fineShrink, coarseShrink);
        const size_t index = (static_cast<size_t>(k) * fine.ny + j) * fine.nx + i;
        for (int c = 0; c < 3; c++)
        {
          field.out[c][index] =
            SampleTrilinear(field.in[c], coarse.nx, coarse.ny, coarse.nz, x, y, z);
        }
      }
    }

    void LaunchDownsample(const float* fullFixed, const float* fullMoving,
                          const uint8_t* fullValid, Extent full, int shrink, float* fixed,
                          float* moving, uint8_t* valid, Extent level, double* validCount,
                          cudaStream_t stream)
    {
      DownsampleKernel<<<VolumeGrid(level), VolumeBlock(), 0, stream>>>(
        fullFixed, fullMoving, fullValid, full, shrink, fixed, moving, valid, level, validCount);
      CheckLaunch("DownsampleKernel");
    }

    void LaunchCountValid(const uint8_t* valid, size_t count, double* validCount,
                          cudaStream_t stream)
    {
      CountValidKernel<<<LinearBlocks(count), kThreads, 0, stream>>>(valid, count, validCount);
      CheckLaunch("CountValidKernel");
    }

    void LaunchUpsampleField(FieldPair field, Extent coarseExtent, int coarseShrink,
                             Extent fineExtent, int fineShrink, cudaStream_t stream)
    {
      UpsampleFieldKernel<<<VolumeGrid(fineExtent), VolumeBlock(), 0, stream>>>(
        field, coarseExtent, coarseShrink, fineExtent, fineShrink);
      CheckLaunch("UpsampleFieldKernel");
    }
  }
}
