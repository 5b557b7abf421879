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
      // A block of 32 x 8 columns marches along z through kMarchZ voxels. Each thread keeps
      // planes k - 1, k and k + 1 of its column in registers, so the z neighbours are read
      // once instead of three times, and adds its sums behind l(k) once for all its voxels
      // (one block-wide sum per kMarchZ planes instead of per two).
      constexpr int kMarchX = 32;
      constexpr int kMarchY = 8;
      constexpr int kMarchZ = 8;

      struct ColumnVoxel
      {
        float s = 0;
        float w = 0;
        bool valid = false;
      };

      // Voxel (column, k) of S and W; beyond the volume's z range it is not valid.
      __device__ inline ColumnVoxel LoadColumnVoxel(const float* __restrict__ fixed,
                                                    const float* __restrict__ warped,
                                                    const uint8_t* __restrict__ valid,
                                                    const Extent& e, size_t column, int k)
      {
        ColumnVoxel c;
        if (k >= 0 && k < e.nz)
        {
          const size_t v = static_cast<size_t>(k) * e.nx * e.ny + column;
          c.valid = valid[v] != 0;
          c.s = fixed[v];
          c.w = warped[v];
        }
        return c;
      }

      // Which in-plane neighbours of a voxel are inside the volume and valid: the same for the
      // gradients of S and of W.
      struct PlaneNeighbours
      {
        bool xLow, xHigh, yLow, yHigh;
      };

      // MaskedGradient of image f at voxel v, whose column's values below, here and above
      // (with their validity) the thread already holds.
      __device__ inline void ColumnGradient(const float* __restrict__ f, size_t v, size_t row,
                                            const PlaneNeighbours& n, bool belowOk, float below,
                                            float here, bool aboveOk, float above,
                                            float3 spacing, float g[3])
      {
        g[0] = MaskedDifference(n.xLow, n.xLow ? f[v - 1] : 0.0f, here, n.xHigh,
                                n.xHigh ? f[v + 1] : 0.0f, spacing.x);
        g[1] = MaskedDifference(n.yLow, n.yLow ? f[v - row] : 0.0f, here, n.yHigh,
                                n.yHigh ? f[v + row] : 0.0f, spacing.y);
        g[2] = MaskedDifference(belowOk, below, here, aboveOk, above, spacing.z);
      }

      __global__ void __launch_bounds__(kMarchX* kMarchY)
        DemonsUpdateKernel(const float* __restrict__ fixed, const float* __restrict__ warped,
                           const uint8_t* __restrict__ valid, Extent e, float3 spacing,
                           float invK, ForceType force, float minDifference, FieldPair u,
                           double* sums, const int* halt)
      {
        __shared__ double scratch[kMarchX * kMarchY / 32];
        if (Halted(halt))
        {
          return;
        }
        const int i = blockIdx.x * kMarchX + threadIdx.x;
        const int j = blockIdx.y * kMarchY + threadIdx.y;
        const int z0 = blockIdx.z * kMarchZ, z1 = min(z0 + kMarchZ, e.nz);
        double update = 0, magnitude = 0;
        if (i < e.nx && j < e.ny)
        {
          const size_t column = static_cast<size_t>(j) * e.nx + i;
          const size_t row = e.nx;
          ColumnVoxel below = LoadColumnVoxel(fixed, warped, valid, e, column, z0 - 1);
          ColumnVoxel here = LoadColumnVoxel(fixed, warped, valid, e, column, z0);
          for (int k = z0; k < z1; k++)
          {
            const ColumnVoxel above = LoadColumnVoxel(fixed, warped, valid, e, column, k + 1);
            const size_t v = static_cast<size_t>(k) * e.nx * e.ny + column;
            const float field[3] = {u.in[0][v], u.in[1][v], u.in[2][v]};
            float step[3] = {0, 0, 0};
            if (here.valid)
            {
              const PlaneNeighbours n{i > 0 && valid[v - 1], i + 1 < e.nx && valid[v + 1],
                                      j > 0 && valid[v - row], j + 1 < e.ny && valid[v + row]};
              float gradS[3], gradW[3];
              ColumnGradient(fixed, v, row, n, below.valid, below.s, here.s, above.valid, above.s,
                             spacing, gradS);
              ColumnGradient(warped, v, row, n, below.valid, below.w, here.w, above.valid, above.w,
                             spacing, gradW);
              DemonsStep(force, here.w - here.s, gradS, gradW, invK, minDifference, step);
              magnitude += sqrtf(field[0] * field[0] + field[1] * field[1] + field[2] * field[2]);
              update += sqrtf(step[0] * step[0] + step[1] * step[1] + step[2] * step[2]);
            }
            for (int c = 0; c < 3; c++)
            {
              u.out[c][v] = field[c] + step[c];
            }
            below = here;
            here = above;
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
      DemonsUpdateKernel<<<MarchGrid(extent, kMarchX, kMarchY, kMarchZ), dim3(kMarchX, kMarchY), 0,
                           stream>>>(
        fixed, warped, valid, extent, make_float3(spacing[0], spacing[1], spacing[2]), invK,
        static_cast<ForceType>(forceType), minDifference, field, sums, halt);
      CheckLaunch("DemonsUpdateKernel");
    }
  }
}
