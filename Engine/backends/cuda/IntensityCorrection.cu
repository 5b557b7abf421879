// Eqs. 3-10 on the device: patch coefficients a, b and the mask xi in one pass over the level,
// then every Jacobi pass of the intensity-weighted fill in one cooperative launch (the passes
// separated by grid-wide barriers, so the host neither waits for nor counts them), then
// S' = a S + b.
#include "KernelCommon.cuh"
#include "PatchMoments.cuh"

#include <cooperative_groups.h>

#include <algorithm>

namespace disc
{
  namespace cuda
  {
    namespace
    {
      // Adds every thread's count to *counter, one atomic per warp; all lanes must call it.
      __device__ inline void CountWarp(unsigned count, unsigned long long* counter)
      {
        const unsigned total = __reduce_add_sync(0xffffffffu, count);
        const unsigned thread = threadIdx.x + blockDim.x * (threadIdx.y + blockDim.y * threadIdx.z);
        if (thread % 32 == 0 && total > 0)
        {
          atomicAdd(counter, static_cast<unsigned long long>(total));
        }
      }

      // a, b and the fill state of valid voxel v from its patch sums; true when masked.
      __device__ inline bool StoreCoefficients(const PatchSums& p, float warped, float fixed,
                                               size_t v, float hu0, float aMin, float aMax,
                                               float* a, float* b, uint16_t* state)
      {
        float av = 1, bv = 0;
        const bool patchOk = PatchCoefficients(p.n, p.sumM, p.sumM2, p.sumS, p.sumS2, av, bv);
        const bool masked = IsMasked(patchOk, av, warped, fixed, hu0, aMin, aMax);
        state[v] = masked ? kFillUnknown : kFillKnown;
        a[v] = masked ? 1.0f : av;
        b[v] = masked ? 0.0f : bv;
        return masked;
      }

      __device__ inline void StoreOutside(size_t v, float* a, float* b, uint16_t* state)
      {
        state[v] = kFillOutside;
        a[v] = 1;
        b[v] = 0;
      }

      // Any patch radius: each thread sums its own box (through L1).
      __global__ void CoefficientsKernel(const float* __restrict__ fixed,
                                         const float* __restrict__ warped,
                                         const uint8_t* __restrict__ valid, Extent e, int3 r,
                                         float hu0, float aMin, float aMax, float* a, float* b,
                                         uint16_t* state, FillProgress* progress,
                                         const int* halt)
      {
        if (Halted(halt))
        {
          return;
        }
        const int i = blockIdx.x * blockDim.x + threadIdx.x;
        const int j = blockIdx.y * blockDim.y + threadIdx.y;
        const int k = blockIdx.z * blockDim.z + threadIdx.z;
        unsigned masked = 0;
        if (i < e.nx && j < e.ny && k < e.nz)
        {
          const size_t v = (static_cast<size_t>(k) * e.ny + j) * e.nx + i;
          if (!valid[v])
          {
            StoreOutside(v, a, b, state);
          }
          else
          {
            const PatchSums p = PatchSumsAt<-1, -1, -1>(fixed, warped, valid, e, r, i, j, k);
            masked = StoreCoefficients(p, warped[v], fixed[v], v, hu0, aMin, aMax, a, b, state);
          }
        }
        CountWarp(masked, &progress->pass[0].unknown);
      }

      // The default 3x3x3 patch: a block of 32 x 8 columns marches along z through kMarchZ
      // voxels. Each plane of W, S and valid (with a one-voxel rim) is read into shared memory
      // once and its 3x3 sums are kept for three planes in registers, so each input is read
      // about 1.7 times instead of 27 times.
      constexpr int kMarchX = 32;
      constexpr int kMarchY = 8;
      constexpr int kMarchZ = 8;

      __global__ void __launch_bounds__(kMarchX* kMarchY)
        CoefficientsMarchKernel(const float* __restrict__ fixed,
                                const float* __restrict__ warped,
                                const uint8_t* __restrict__ valid, Extent e, float hu0,
                                float aMin, float aMax, float* a, float* b, uint16_t* state,
                                FillProgress* progress, const int* halt)
      {
        if (Halted(halt))
        {
          return;
        }
        __shared__ float tileW[kMarchY + 2][kMarchX + 2];
        __shared__ float tileS[kMarchY + 2][kMarchX + 2];
        __shared__ bool tileValid[kMarchY + 2][kMarchX + 2];
        const int tx = threadIdx.x, ty = threadIdx.y;
        const int i = blockIdx.x * kMarchX + tx, j = blockIdx.y * kMarchY + ty;
        const int z0 = blockIdx.z * kMarchZ, z1 = min(z0 + kMarchZ, e.nz);
        PatchSums plane[3];  // 3x3 sums of planes z - 2, z - 1, z
        float previousW = 0, previousS = 0;
        bool previousValid = false;
        unsigned masked = 0;
        for (int z = z0 - 1; z <= z1; z++)
        {
          __syncthreads();  // the previous plane's readers are done
          for (int t = ty * kMarchX + tx; t < (kMarchX + 2) * (kMarchY + 2);
               t += kMarchX * kMarchY)
          {
            const int lx = t % (kMarchX + 2), ly = t / (kMarchX + 2);
            const int x = blockIdx.x * kMarchX + lx - 1, y = blockIdx.y * kMarchY + ly - 1;
            float w = 0, s = 0;
            bool use = false;
            if (x >= 0 && x < e.nx && y >= 0 && y < e.ny && z >= 0 && z < e.nz)
            {
              const size_t v = (static_cast<size_t>(z) * e.ny + y) * e.nx + x;
              use = valid[v] != 0;
              w = warped[v];
              s = fixed[v];
            }
            tileW[ly][lx] = w;
            tileS[ly][lx] = s;
            tileValid[ly][lx] = use;
          }
          __syncthreads();
          plane[0] = plane[1];
          plane[1] = plane[2];
          PatchSums& current = plane[2];
          current = PatchSums();
#pragma unroll
          for (int dy = 0; dy < 3; dy++)
          {
#pragma unroll
            for (int dx = 0; dx < 3; dx++)
            {
              if (tileValid[ty + dy][tx + dx])
              {
                const double m = tileW[ty + dy][tx + dx], s = tileS[ty + dy][tx + dx];
                current.n += 1;
                current.sumM += m;
                current.sumM2 += m * m;
                current.sumS += s;
                current.sumS2 += s * s;
              }
            }
          }
          const int k = z - 1;  // the voxel whose three planes are now summed
          if (k >= z0 && i < e.nx && j < e.ny)
          {
            const size_t v = (static_cast<size_t>(k) * e.ny + j) * e.nx + i;
            if (!previousValid)
            {
              StoreOutside(v, a, b, state);
            }
            else
            {
              masked += StoreCoefficients(Sum(Sum(plane[0], plane[1]), plane[2]), previousW,
                                          previousS, v, hu0, aMin, aMax, a, b, state);
            }
          }
          previousW = tileW[ty + 1][tx + 1];
          previousS = tileS[ty + 1][tx + 1];
          previousValid = tileValid[ty + 1][tx + 1];
        }
        CountWarp(masked, &progress->pass[0].unknown);
      }

      // The fill works on tiles of 32 x 8 x 4 voxels, a thread per column of 4.
      constexpr int kFillX = 32;
      constexpr int kFillY = 8;
      constexpr int kFillZ = 4;
      constexpr int kFillThreads = kFillX * kFillY;

      struct FillArgs
      {
        const float* fixed;
        Extent e;
        int3 r;
        float invH2;
        float* a;
        float* b;
        uint16_t* state;
        FillProgress* progress;
        const int* halt;
        int3 tiles;
      };

      struct FillSums
      {
        float sumW = 0;
        float sumWA = 0;
        float sumWB = 0;
        float sumA = 0;
        float sumB = 0;
        int known = 0;
      };

      __device__ inline void AddNeighbour(float s, float a, float b, float centre, float invH2,
                                          FillSums& f)
      {
        const float w = FillWeight(s, centre, invH2);
        f.sumW += w;
        f.sumWA += w * a;
        f.sumWB += w * b;
        f.sumA += a;
        f.sumB += b;
        f.known++;
      }

      // Known before pass p (filled by an earlier pass, or never masked).
      __device__ inline bool KnownBefore(uint16_t state, int p)
      {
        return state >= kFillKnown && state <= p;
      }

      __device__ inline FillPassCount LoadCount(const FillPassCount& c)
      {
        // Past L1: the counters were last changed by other blocks' atomics.
        return FillPassCount{__ldcg(&c.unknown), __ldcg(&c.filled)};
      }

      __host__ __device__ inline size_t TileEntries(int3 r)
      {
        return static_cast<size_t>(kFillX + 2 * r.x) * (kFillY + 2 * r.y) * (kFillZ + 2 * r.z);
      }

      // Pass p over one tile. With `Tiled`, S, a, b and "known before p" of the tile and its
      // rim are first read into shared memory (each once, instead of once per unknown
      // neighbour); else each unknown voxel reads its neighbours itself. Either way the
      // neighbours are summed in the CPU's order (z, y, x ascending).
      template <bool Tiled>
      __device__ void FillTile(const FillArgs& g, int tile, int p, float* shared,
                               unsigned& filled, unsigned& unknown)
      {
        const Extent& e = g.e;
        const int3 r = g.r;
        const int ox = (tile % g.tiles.x) * kFillX;
        const int oy = (tile / g.tiles.x % g.tiles.y) * kFillY;
        const int oz = (tile / (g.tiles.x * g.tiles.y)) * kFillZ;
        const int i = ox + threadIdx.x, j = oy + threadIdx.y;
        unsigned mine = 0;  // bit z: voxel (i, j, oz + z) is unknown
        if (i < e.nx && j < e.ny)
        {
          for (int z = 0; z < kFillZ && oz + z < e.nz; z++)
          {
            const size_t v = (static_cast<size_t>(oz + z) * e.ny + j) * e.nx + i;
            mine |= (g.state[v] == kFillUnknown ? 1u : 0u) << z;
          }
        }
        if (!__syncthreads_or(mine != 0))
        {
          return;  // uniform in the block
        }
        const int hx = kFillX + 2 * r.x, hy = kFillY + 2 * r.y;
        const int entries = static_cast<int>(TileEntries(r));
        float* tileS = shared;
        float* tileA = shared + entries;
        float* tileB = shared + 2 * entries;
        uint8_t* tileKnown = reinterpret_cast<uint8_t*>(shared + 3 * entries);
        if (Tiled)
        {
          for (int t = threadIdx.y * kFillX + threadIdx.x; t < entries; t += kFillThreads)
          {
            const int x = ox + t % hx - r.x;
            const int y = oy + t / hx % hy - r.y;
            const int z = oz + t / (hx * hy) - r.z;
            bool known = false;
            if (x >= 0 && x < e.nx && y >= 0 && y < e.ny && z >= 0 && z < e.nz)
            {
              const size_t v = (static_cast<size_t>(z) * e.ny + y) * e.nx + x;
              known = KnownBefore(g.state[v], p);
              if (known)
              {
                tileS[t] = g.fixed[v];
                tileA[t] = g.a[v];
                tileB[t] = g.b[v];
              }
            }
            tileKnown[t] = known;
          }
          __syncthreads();
        }
        for (int z = 0; z < kFillZ; z++)
        {
          if (!(mine & (1u << z)))
          {
            continue;
          }
          const int k = oz + z;
          const size_t v = (static_cast<size_t>(k) * e.ny + j) * e.nx + i;
          const float centre = g.fixed[v];
          FillSums f;
          const int z0 = max(k - r.z, 0), z1 = min(k + r.z, e.nz - 1);
          const int y0 = max(j - r.y, 0), y1 = min(j + r.y, e.ny - 1);
          const int x0 = max(i - r.x, 0), x1 = min(i + r.x, e.nx - 1);
          for (int zz = z0; zz <= z1; zz++)
          {
            for (int yy = y0; yy <= y1; yy++)
            {
              if (Tiled)
              {
                const int row = ((zz - oz + r.z) * hy + (yy - oy + r.y)) * hx - ox + r.x;
                for (int xx = x0; xx <= x1; xx++)
                {
                  if (tileKnown[row + xx])
                  {
                    AddNeighbour(tileS[row + xx], tileA[row + xx], tileB[row + xx], centre,
                                 g.invH2, f);
                  }
                }
              }
              else
              {
                const size_t row = (static_cast<size_t>(zz) * e.ny + yy) * e.nx;
                for (int xx = x0; xx <= x1; xx++)
                {
                  if (KnownBefore(g.state[row + xx], p))
                  {
                    AddNeighbour(g.fixed[row + xx], g.a[row + xx], g.b[row + xx], centre,
                                 g.invH2, f);
                  }
                }
              }
            }
          }
          if (f.known > 0)
          {
            g.a[v] = f.sumW > 0 ? f.sumWA / f.sumW : f.sumA / f.known;
            g.b[v] = f.sumW > 0 ? f.sumWB / f.sumW : f.sumB / f.known;
            g.state[v] = static_cast<uint16_t>(kFillKnown + p);
            filled++;
          }
          else
          {
            unknown++;
          }
        }
        if (Tiled)
        {
          __syncthreads();  // before the next tile overwrites the shared tile
        }
      }

      // Passes run while voxels are unknown and the previous pass filled some; the counters
      // every block reads after a barrier are the same, so all leave the loop together.
      template <bool Tiled>
      __global__ void __launch_bounds__(kFillThreads) FillKernel(FillArgs g)
      {
        if (Halted(g.halt))
        {
          return;
        }
        extern __shared__ float shared[];
        cooperative_groups::grid_group grid = cooperative_groups::this_grid();
        const bool leader = blockIdx.x == 0 && threadIdx.x == 0 && threadIdx.y == 0;
        const int tiles = g.tiles.x * g.tiles.y * g.tiles.z;
        FillPassCount before = LoadCount(g.progress->pass[0]);
        if (leader)
        {
          g.progress->masked = before.unknown;
        }
        int p = 1;
        while (before.unknown > 0 && (p == 1 || before.filled > 0) && p <= kMaxFillPasses)
        {
          if (leader)
          {
            g.progress->pass[(p + 1) % 3] = FillPassCount{0, 0};
          }
          unsigned filled = 0, unknown = 0;
          for (int tile = blockIdx.x; tile < tiles; tile += gridDim.x)
          {
            FillTile<Tiled>(g, tile, p, shared, filled, unknown);
          }
          CountWarp(filled, &g.progress->pass[p % 3].filled);
          CountWarp(unknown, &g.progress->pass[p % 3].unknown);
          grid.sync();
          before = LoadCount(g.progress->pass[p % 3]);
          p++;
        }
        if (leader)
        {
          g.progress->passes = p - 1;
          g.progress->unfilled = before.unknown;
        }
      }

      __global__ void ApplyCorrectionKernel(const float* __restrict__ fixed,
                                            const float* __restrict__ a,
                                            const float* __restrict__ b,
                                            const uint8_t* __restrict__ valid, size_t count,
                                            float* __restrict__ corrected, double* sums,
                                            const int* halt)
      {
        __shared__ double scratch[kThreads / 32];
        if (Halted(halt))
        {
          return;
        }
        double sumA = 0, sumB = 0;
        for (size_t v = blockIdx.x * static_cast<size_t>(blockDim.x) + threadIdx.x; v < count;
             v += static_cast<size_t>(gridDim.x) * blockDim.x)
        {
          if (valid[v])
          {
            corrected[v] = a[v] * fixed[v] + b[v];
            sumA += a[v];
            sumB += b[v];
          }
          else
          {
            corrected[v] = fixed[v];
          }
        }
        BlockAtomicAdd(sumA, sums + 0, scratch);
        BlockAtomicAdd(sumB, sums + 1, scratch);
      }
    }

    void LaunchCoefficients(const float* fixed, const float* warped, const uint8_t* valid,
                            Extent extent, std::array<int, 3> patchRadius, float hu0,
                            float aMin, float aMax, float* a, float* b, uint16_t* state,
                            FillProgress* progress, const int* halt, cudaStream_t stream)
    {
      if (patchRadius == std::array<int, 3>{{1, 1, 1}})  // the default 3x3x3 patch
      {
        const dim3 grid((extent.nx + kMarchX - 1) / kMarchX, (extent.ny + kMarchY - 1) / kMarchY,
                        (extent.nz + kMarchZ - 1) / kMarchZ);
        CoefficientsMarchKernel<<<grid, dim3(kMarchX, kMarchY), 0, stream>>>(
          fixed, warped, valid, extent, hu0, aMin, aMax, a, b, state, progress, halt);
      }
      else
      {
        CoefficientsKernel<<<VolumeGrid(extent), VolumeBlock(), 0, stream>>>(
          fixed, warped, valid, extent, ToInt3(patchRadius), hu0, aMin, aMax, a, b, state,
          progress, halt);
      }
      CheckLaunch("CoefficientsKernel");
    }

    FillLaunch PrepareFill(std::array<int, 3> fillRadius)
    {
      FillLaunch launch;
      launch.radius = ToInt3(fillRadius);
      int device = 0, cooperative = 0, processors = 0, sharedLimit = 0;
      CheckCuda(cudaGetDevice(&device), "cudaGetDevice");
      CheckCuda(cudaDeviceGetAttribute(&cooperative, cudaDevAttrCooperativeLaunch, device),
                "cudaDeviceGetAttribute");
      if (!cooperative)
      {
        throw Exception(ErrorKind::Device, "the CUDA device does not support cooperative launches");
      }
      CheckCuda(cudaDeviceGetAttribute(&processors, cudaDevAttrMultiProcessorCount, device),
                "cudaDeviceGetAttribute");
      CheckCuda(cudaDeviceGetAttribute(&sharedLimit, cudaDevAttrMaxSharedMemoryPerBlockOptin,
                                       device),
                "cudaDeviceGetAttribute");
      // S, a, b (4 bytes each) and "known" (1 byte) per entry of the tile and its rim.
      const size_t tileBytes = TileEntries(launch.radius) * 13;
      const bool tiled = tileBytes <= static_cast<size_t>(sharedLimit);
      const void* kernel = tiled ? reinterpret_cast<const void*>(&FillKernel<true>)
                                 : reinterpret_cast<const void*>(&FillKernel<false>);
      launch.sharedBytes = tiled ? tileBytes : 0;
      if (tiled)
      {
        // The device's whole allowance, so that back ends with other radii can share the kernel.
        CheckCuda(cudaFuncSetAttribute(kernel, cudaFuncAttributeMaxDynamicSharedMemorySize,
                                       sharedLimit),
                  "cudaFuncSetAttribute");
      }
      int perProcessor = 0;
      CheckCuda(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perProcessor, kernel, kFillThreads,
                                                              launch.sharedBytes),
                "cudaOccupancyMaxActiveBlocksPerMultiprocessor");
      if (perProcessor < 1)
      {
        throw Exception(ErrorKind::Device, "the CUDA fill kernel does not fit on a multiprocessor");
      }
      launch.blocks = perProcessor * processors;
      return launch;
    }

    void LaunchFill(const FillLaunch& launch, const float* fixed, Extent extent, float invH2,
                    float* a, float* b, uint16_t* state, FillProgress* progress,
                    const int* halt, cudaStream_t stream)
    {
      FillArgs args{fixed, extent, launch.radius, invH2, a, b, state, progress, halt,
                    make_int3((extent.nx + kFillX - 1) / kFillX, (extent.ny + kFillY - 1) / kFillY,
                              (extent.nz + kFillZ - 1) / kFillZ)};
      const int tiles = args.tiles.x * args.tiles.y * args.tiles.z;
      const dim3 grid(std::min(launch.blocks, tiles)), block(kFillX, kFillY);
      void* parameters[] = {&args};
      const void* kernel = launch.sharedBytes > 0
                             ? reinterpret_cast<const void*>(&FillKernel<true>)
                             : reinterpret_cast<const void*>(&FillKernel<false>);
      CheckCuda(cudaLaunchCooperativeKernel(kernel, grid, block, parameters, launch.sharedBytes,
                                            stream),
                "FillKernel");
    }

    void LaunchApplyCorrection(const float* fixed, const float* a, const float* b,
                               const uint8_t* valid, size_t count, float* corrected,
                               double* sums, const int* halt, cudaStream_t stream)
    {
      ApplyCorrectionKernel<<<LinearBlocks(count), kThreads, 0, stream>>>(
        fixed, a, b, valid, count, corrected, sums, halt);
      CheckLaunch("ApplyCorrectionKernel");
    }
  }
}
