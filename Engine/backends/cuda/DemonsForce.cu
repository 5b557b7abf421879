// Eq. 1: the double-force (or passive / active) demons update on valid voxels, with the
// masked central-difference gradients of PointwiseMath.h, and the sums behind l(k). The field
// goes from one slot set to the other, so the smoothing that follows ends where it began.
#include "../../PointwiseMath.h"
#include "KernelCommon.cuh"

namespace disc
{
  namespace cuda
  {
    namespace
    {
      __global__ void DemonsUpdateKernel(const float* __restrict__ fixed,
                                         const float* __restrict__ warped,
                                         const uint8_t* __restrict__ valid, Extent e,
                                         float3 spacing, float invK, ForceType force,
                                         float minDifference, FieldPair u, double* sums,
                                         const int* halt)
      {
        __shared__ double scratch[256 / 32];
        if (Halted(halt))
        {
          return;
        }
        const int i = blockIdx.x * blockDim.x + threadIdx.x;
        const int j = blockIdx.y * blockDim.y + threadIdx.y;
        const int k = blockIdx.z * blockDim.z + threadIdx.z;
        double update = 0, magnitude = 0;
        if (i < e.nx && j < e.ny && k < e.nz)
        {
          const size_t v = (static_cast<size_t>(k) * e.ny + j) * e.nx + i;
          const float field[3] = {u.in[0][v], u.in[1][v], u.in[2][v]};
          float step[3] = {0, 0, 0};
          if (valid[v])
          {
            const float h[3] = {spacing.x, spacing.y, spacing.z};
            float gradS[3], gradW[3];
            MaskedGradient(fixed, valid, e.nx, e.ny, e.nz, i, j, k, h, gradS);
            MaskedGradient(warped, valid, e.nx, e.ny, e.nz, i, j, k, h, gradW);
            DemonsStep(force, warped[v] - fixed[v], gradS, gradW, invK, minDifference,
                       step);
            magnitude = sqrtf(field[0] * field[0] + field[1] * field[1] + field[2] * field[2]);
            update = sqrtf(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
          }
          for (int c = 0; c < 3; c++)
          {
            u.out[c][v] = field[c] + step[c];
          }
        }
        BlockAtomicAdd(update, sums + 0, scratch);
        BlockAtomicAdd(magnitude, sums + 1, scratch);
      }
    }

    void LaunchDemonsUpdate(const float* fixed, const float* warped, const uint8_t* valid,
                            Extent extent, std::array<float, 3> spacing, float invK,
                            int forceType, float minDifference, FieldPair field, double* sums,
                            const int* halt, cudaStream_t stream)
    {
      DemonsUpdateKernel<<<VolumeGrid(extent), VolumeBlock(), 0, stream>>>(
        fixed, warped, valid, extent, make_float3(spacing[0], spacing[1], spacing[2]), invK,
        static_cast<ForceType>(forceType), minDifference, field, sums, halt);
      CheckLaunch("DemonsUpdateKernel");
    }
  }
}
