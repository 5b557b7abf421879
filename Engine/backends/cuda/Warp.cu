// W(x) = M(x + u(x)): the moving image pulled through the field, trilinear with clamped
// borders (SampleTrilinear of PointwiseMath.h), the field converted from mm to voxels.
#include "../../PointwiseMath.h"
#include "KernelCommon.cuh"

namespace disc
{
  namespace cuda
  {
    namespace
    {
      struct FieldIn
      {
        const float* c[3];
      };

      __global__ void WarpKernel(const float* __restrict__ moving, FieldIn u, Extent e,
                                 float3 inverseSpacing, float* __restrict__ warped,
                                 const int* halt)
      {
        const int i = blockIdx.x * blockDim.x + threadIdx.x;
        const int j = blockIdx.y * blockDim.y + threadIdx.y;
        const int k = blockIdx.z * blockDim.z + threadIdx.z;
        if (i >= e.nx || j >= e.ny || k >= e.nz || Halted(halt))
        {
          return;
        }
        const size_t v = (static_cast<size_t>(k) * e.ny + j) * e.nx + i;
        warped[v] = SampleTrilinear(moving, e.nx, e.ny, e.nz, i + u.c[0][v] * inverseSpacing.x,
                                    j + u.c[1][v] * inverseSpacing.y,
                                    k + u.c[2][v] * inverseSpacing.z);
      }
    }

    void LaunchWarp(const float* moving, const float* const field[3], Extent extent,
                    std::array<float, 3> inverseSpacing, float* warped, const int* halt,
                    cudaStream_t stream)
    {
      const FieldIn u{{field[0], field[1], field[2]}};
      WarpKernel<<<VolumeGrid(extent), VolumeBlock(), 0, stream>>>(
        moving, u, extent, make_float3(inverseSpacing[0], inverseSpacing[1], inverseSpacing[2]),
        warped, halt);
      CheckLaunch("WarpKernel");
    }
  }
}
