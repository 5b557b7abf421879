#pragma once
// The patch moments of eqs. 3-6 at one voxel: sums over the valid voxels of the box (clipped
// to the volume) of M, M^2, S and S^2 in double precision, as the CPU's box sums give them.
// Template radii (>= 0) unroll the box so its loads are independent and in flight together;
// -1 takes the radius from the argument.
#include "../../PointwiseMath.h"
#include "Launchers.cuh"

namespace disc
{
  namespace cuda
  {
    struct PatchSums
    {
      double n = 0;
      double sumM = 0;
      double sumM2 = 0;
      double sumS = 0;
      double sumS2 = 0;
    };

    __device__ inline PatchSums Sum(const PatchSums& x, const PatchSums& y)
    {
      PatchSums s;
      s.n = x.n + y.n;
      s.sumM = x.sumM + y.sumM;
      s.sumM2 = x.sumM2 + y.sumM2;
      s.sumS = x.sumS + y.sumS;
      s.sumS2 = x.sumS2 + y.sumS2;
      return s;
    }

    template <int Rx, int Ry, int Rz>
    __device__ inline PatchSums PatchSumsAt(const float* __restrict__ fixed,
                                            const float* __restrict__ moving,
                                            const uint8_t* __restrict__ valid, const Extent& e,
                                            int3 r, int i, int j, int k)
    {
      const int rx = Rx >= 0 ? Rx : r.x, ry = Ry >= 0 ? Ry : r.y, rz = Rz >= 0 ? Rz : r.z;
      PatchSums p;
#pragma unroll
      for (int dz = -rz; dz <= rz; dz++)
      {
        const int z = k + dz;
        const bool zIn = z >= 0 && z < e.nz;
        const int zc = min(max(z, 0), e.nz - 1);
#pragma unroll
        for (int dy = -ry; dy <= ry; dy++)
        {
          const int y = j + dy;
          const bool yzIn = zIn && y >= 0 && y < e.ny;
          const size_t row = (static_cast<size_t>(zc) * e.ny + min(max(y, 0), e.ny - 1)) * e.nx;
#pragma unroll
          for (int dx = -rx; dx <= rx; dx++)
          {
            const int x = i + dx;
            const size_t index = row + min(max(x, 0), e.nx - 1);
            const bool use = valid[index] && yzIn && x >= 0 && x < e.nx;
            const double m = moving[index];
            const double s = fixed[index];
            if (use)
            {
              p.n += 1;
              p.sumM += m;
              p.sumM2 += m * m;
              p.sumS += s;
              p.sumS2 += s * s;
            }
          }
        }
      }
      return p;
    }
  }
}
