// Eqs. 3-10 on the device: patch coefficients a, b and the mask xi in one pass over the level,
// then every Jacobi pass of the intensity-weighted fill in one cooperative launch (the passes
// separated by grid-wide barriers, so the host neither waits for nor counts them), each pass
// weighing only the voxels it fills, then S' = a S + b.
#include "FillBits.h"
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
      // about 1.7 times instead of 27 times. The next plane's loads are issued before the
      // current plane is summed, so that their latency overlaps the sums.
      constexpr int kMarchX = 32;
      constexpr int kMarchY = 8;
      constexpr int kMarchZ = 8;

      // A plane of W, S and valid with a one-voxel rim: (kMarchX + 2) x (kMarchY + 2) entries,
      // at most two per thread of the block.
      constexpr int kMarchEntries = (kMarchX + 2) * (kMarchY + 2);
      static_assert(kMarchEntries <= 2 * kMarchX * kMarchY, "two plane entries per thread");

      struct PlaneEntries
      {
        float w[2] = {0, 0};
        float s[2] = {0, 0};
        bool use[2] = {false, false};
      };

      // Entries thread + q kMarchX kMarchY (q = 0, 1) of plane z of the block's tile; outside
      // the volume W = S = 0, not valid.
      __device__ inline PlaneEntries LoadPlane(const float* __restrict__ fixed,
                                               const float* __restrict__ warped,
                                               const uint8_t* __restrict__ valid,
                                               const Extent& e, int thread, int z)
      {
        PlaneEntries p;
#pragma unroll
        for (int q = 0; q < 2; q++)
        {
          const int t = thread + q * kMarchX * kMarchY;
          const int lx = t % (kMarchX + 2), ly = t / (kMarchX + 2);
          const int x = blockIdx.x * kMarchX + lx - 1, y = blockIdx.y * kMarchY + ly - 1;
          if (t < kMarchEntries && x >= 0 && x < e.nx && y >= 0 && y < e.ny && z >= 0 &&
              z < e.nz)
          {
            const size_t v = (static_cast<size_t>(z) * e.ny + y) * e.nx + x;
            p.use[q] = valid[v] != 0;
            p.w[q] = warped[v];
            p.s[q] = fixed[v];
          }
        }
        return p;
      }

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
        const int thread = ty * kMarchX + tx;
        PlaneEntries next = LoadPlane(fixed, warped, valid, e, thread, z0 - 1);
        for (int z = z0 - 1; z <= z1; z++)
        {
          __syncthreads();  // the previous plane's readers are done
#pragma unroll
          for (int q = 0; q < 2; q++)
          {
            const int t = thread + q * kMarchX * kMarchY;
            if (t < kMarchEntries)
            {
              const int lx = t % (kMarchX + 2), ly = t / (kMarchX + 2);
              tileW[ly][lx] = next.w[q];
              tileS[ly][lx] = next.s[q];
              tileValid[ly][lx] = next.use[q];
            }
          }
          if (z < z1)
          {
            next = LoadPlane(fixed, warped, valid, e, thread, z + 1);  // in flight meanwhile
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

      // The fill keeps one bit per voxel in rows of 32-bit words along x (FillMaskWords):
      // the voxels known before pass p (known[p % 2]) and those still unknown. Each pass
      // first finds its frontier, the unknown voxels with a known voxel in their box, word by
      // word (a bitwise dilation of the known mask), and lists them; then one thread per
      // listed voxel sums its known neighbours. Every masked voxel is weighed exactly once,
      // in the pass that fills it, by a warp of voxels that are all filled in that pass.
      constexpr int kFillThreads = 256;
      constexpr unsigned kAllLanes = 0xffffffffu;

      struct FillArgs
      {
        const float* fixed;
        Extent e;
        int3 r;
        float invH2;
        float* a;
        float* b;
        const uint16_t* state;
        FillProgress* progress;
        FillScratch scratch;
        const int* halt;
        int rowWords;
        size_t words;  // rowWords x ny x nz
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

      __device__ inline FillPassCount LoadCount(const FillPassCount& c)
      {
        // Past L1: the counters were last changed by other blocks' atomics.
        return FillPassCount{__ldcg(&c.unknown), __ldcg(&c.filled)};
      }

      // The masks are written inside the kernel: plain loads (never the read-only path) in
      // FillBits.h, which the grid barriers order after the writes of the phases before.

      // Appends the voxels of `bits` (word `word` of the masks) to `list` at *cursor, in
      // ascending order within the warp; every lane must call it.
      __device__ inline void AppendVoxels(uint32_t bits, size_t word, const FillArgs& g,
                                          uint32_t* list, unsigned long long* cursor)
      {
        const int lane = threadIdx.x % 32;
        const unsigned count = __popc(bits);
        unsigned end = count;  // inclusive prefix sum over the warp
        for (int d = 1; d < 32; d *= 2)
        {
          const unsigned before = __shfl_up_sync(kAllLanes, end, d);
          end += lane >= d ? before : 0u;
        }
        const unsigned total = __shfl_sync(kAllLanes, end, 31);
        unsigned long long base = 0;
        if (lane == 31 && total > 0)
        {
          base = atomicAdd(cursor, static_cast<unsigned long long>(total));
        }
        base = __shfl_sync(kAllLanes, base, 31);
        size_t at = base + end - count;
        const size_t first = (word / g.rowWords) * g.e.nx + (word % g.rowWords) * 32;
        while (bits != 0)
        {
          list[at++] = static_cast<uint32_t>(first + __ffs(bits) - 1);
          bits &= bits - 1;
        }
      }

      // The known mask of pass p (selected, not indexed, so the arguments stay in their own
      // memory instead of being copied to the stack).
      __device__ inline uint32_t* KnownMask(const FillArgs& g, int p)
      {
        return p % 2 == 0 ? g.scratch.known[0] : g.scratch.known[1];
      }

      // The grid-stride loops below run over their items rounded up to whole warps, so that
      // every lane of a warp runs the same iterations (the warp-collective helpers above need
      // all of them).
      __device__ inline size_t GridThread()
      {
        return static_cast<size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
      }

      __device__ inline size_t GridThreads()
      {
        return static_cast<size_t>(gridDim.x) * blockDim.x;
      }

      // The masks from the coefficients' states: known before pass 1 and unknown.
      __device__ void MarkStates(const FillArgs& g)
      {
        const size_t threads = g.words * 32;
        for (size_t t = GridThread(); t < threads; t += GridThreads())
        {
          const size_t word = t / 32;
          const int x = static_cast<int>(word % g.rowWords) * 32 + static_cast<int>(t % 32);
          const uint16_t state =
            x < g.e.nx ? g.state[(word / g.rowWords) * g.e.nx + x] : kFillOutside;
          const uint32_t known = __ballot_sync(kAllLanes, state == kFillKnown);
          const uint32_t unknown = __ballot_sync(kAllLanes, state == kFillUnknown);
          if (t % 32 == 0)
          {
            g.scratch.known[1][word] = known;
            g.scratch.unknown[word] = unknown;
          }
        }
      }

      // Pass p, first phase: the frontier (unknown voxels with a voxel known before p in their
      // box) is listed, leaves the unknown mask and joins the known mask of pass p + 1;
      // count.filled counts the frontier, count.unknown the voxels left unknown.
      __device__ void FindFrontier(const FillArgs& g, int p, FillPassCount& count)
      {
        const uint32_t* known = KnownMask(g, p);
        uint32_t* knownNext = KnownMask(g, p + 1);
        const Extent& e = g.e;
        const size_t threads = (g.words + 31) / 32 * 32;
        for (size_t w = GridThread(); w < threads; w += GridThreads())
        {
          uint32_t frontier = 0, remaining = 0;
          if (w < g.words)
          {
            const uint32_t unknown = g.scratch.unknown[w];
            if (unknown != 0)
            {
              const int wx = static_cast<int>(w % g.rowWords);
              const int row = static_cast<int>(w / g.rowWords);
              const int j = row % e.ny, k = row / e.ny;
              uint32_t reach = 0;
              for (int zz = max(k - g.r.z, 0); zz <= min(k + g.r.z, e.nz - 1); zz++)
              {
                for (int yy = max(j - g.r.y, 0); yy <= min(j + g.r.y, e.ny - 1); yy++)
                {
                  const size_t r = static_cast<size_t>(zz) * e.ny + yy;
                  reach |= DilateAlongX(known + r * g.rowWords, wx, g.rowWords, g.r.x);
                }
                if ((reach & unknown) == unknown)
                {
                  break;  // every unknown voxel of the word is reached already
                }
              }
              frontier = reach & unknown;
              remaining = unknown & ~frontier;
              g.scratch.unknown[w] = remaining;
            }
            knownNext[w] = known[w] | frontier;
          }
          AppendVoxels(frontier, w, g, g.scratch.frontier, &count.filled);
          CountWarp(__popc(remaining), &count.unknown);
        }
      }

      // Pass p, second phase: each listed voxel takes the intensity-weighted average of its
      // neighbours known before p (the plain average if every weight underflows), summed in
      // the CPU's order (z, y, x ascending). No voxel of the list is known before p, so none
      // of the a, b written here is read in this pass (Jacobi).
      __device__ void FillFrontier(const FillArgs& g, int p, size_t count)
      {
        const uint32_t* known = KnownMask(g, p);
        const Extent& e = g.e;
        const int3 r = g.r;
        for (size_t t = GridThread(); t < count; t += GridThreads())
        {
          const size_t v = g.scratch.frontier[t];
          const int i = static_cast<int>(v % e.nx);
          const int j = static_cast<int>(v / e.nx % e.ny);
          const int k = static_cast<int>(v / (static_cast<size_t>(e.nx) * e.ny));
          const float centre = g.fixed[v];
          const int x0 = max(i - r.x, 0), x1 = min(i + r.x, e.nx - 1);
          FillSums f;
          for (int zz = max(k - r.z, 0); zz <= min(k + r.z, e.nz - 1); zz++)
          {
            for (int yy = max(j - r.y, 0); yy <= min(j + r.y, e.ny - 1); yy++)
            {
              const size_t row = static_cast<size_t>(zz) * e.ny + yy;
              const uint32_t* words = known + row * g.rowWords;
              for (int w = x0 / 32; w <= x1 / 32; w++)
              {
                uint32_t bits = words[w] & RangeBits(w, x0, x1);
                while (bits != 0)
                {
                  const size_t n = row * e.nx + 32 * w + __ffs(bits) - 1;
                  bits &= bits - 1;
                  AddNeighbour(g.fixed[n], g.a[n], g.b[n], centre, g.invH2, f);
                }
              }
            }
          }
          // f.known >= 1: the frontier was found from the same known mask.
          g.a[v] = f.sumW > 0 ? f.sumWA / f.sumW : f.sumA / f.known;
          g.b[v] = f.sumW > 0 ? f.sumWB / f.sumW : f.sumB / f.known;
        }
      }

      // Passes run while voxels are unknown; a pass whose frontier is empty fills nothing and
      // ends the fill (it counts as a pass, as on the CPU). The counters every block reads
      // after a barrier are the same, so all leave the loop together. Pass p counts into
      // pass[p % 3] (pass 0 is the mask, counted by the coefficients) and clears
      // pass[(p + 1) % 3] for the next one.
      __global__ void __launch_bounds__(kFillThreads) FillKernel(FillArgs g)
      {
        if (Halted(g.halt))
        {
          return;
        }
        cooperative_groups::grid_group grid = cooperative_groups::this_grid();
        const bool leader = blockIdx.x == 0 && threadIdx.x == 0;
        if (leader)
        {
          g.progress->pass[1] = FillPassCount{0, 0};
          g.progress->pass[2] = FillPassCount{0, 0};
        }
        MarkStates(g);
        grid.sync();
        unsigned long long unknown = LoadCount(g.progress->pass[0]).unknown;
        if (leader)
        {
          g.progress->masked = unknown;
        }
        int p = 1, passes = 0;
        while (unknown > 0)
        {
          FillPassCount& count = g.progress->pass[p % 3];
          if (leader && p > 1)
          {
            g.progress->pass[(p + 1) % 3] = FillPassCount{0, 0};
          }
          FindFrontier(g, p, count);
          grid.sync();
          const FillPassCount found = LoadCount(count);
          passes = p;
          if (found.filled == 0)
          {
            break;  // no known voxel reaches the rest: they keep a = 1, b = 0
          }
          FillFrontier(g, p, found.filled);
          grid.sync();  // before the next pass rewrites the list and the other known mask
          unknown = found.unknown;
          p++;
        }
        if (leader)
        {
          g.progress->passes = passes;
          g.progress->unfilled = unknown;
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
        CoefficientsMarchKernel<<<MarchGrid(extent, kMarchX, kMarchY, kMarchZ), dim3(kMarchX, kMarchY), 0,
                                  stream>>>(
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
      if (fillRadius[0] < 0 || fillRadius[0] > 32 || fillRadius[1] < 0 || fillRadius[2] < 0)
      {
        throw Exception(ErrorKind::BadParameter,
                        "CUDA back end: the fill radius along x must be in [0, 32]");
      }
      FillLaunch launch;
      launch.radius = ToInt3(fillRadius);
      int device = 0, cooperative = 0, processors = 0;
      CheckCuda(cudaGetDevice(&device), "cudaGetDevice");
      CheckCuda(cudaDeviceGetAttribute(&cooperative, cudaDevAttrCooperativeLaunch, device),
                "cudaDeviceGetAttribute");
      if (!cooperative)
      {
        throw Exception(ErrorKind::Device, "the CUDA device does not support cooperative launches");
      }
      CheckCuda(cudaDeviceGetAttribute(&processors, cudaDevAttrMultiProcessorCount, device),
                "cudaDeviceGetAttribute");
      int perProcessor = 0;
      CheckCuda(cudaOccupancyMaxActiveBlocksPerMultiprocessor(
                  &perProcessor, reinterpret_cast<const void*>(&FillKernel), kFillThreads, 0),
                "cudaOccupancyMaxActiveBlocksPerMultiprocessor");
      if (perProcessor < 1)
      {
        throw Exception(ErrorKind::Device, "the CUDA fill kernel does not fit on a multiprocessor");
      }
      launch.blocks = perProcessor * processors;
      return launch;
    }

    void LaunchFill(const FillLaunch& launch, const float* fixed, Extent extent, float invH2,
                    float* a, float* b, const uint16_t* state, FillProgress* progress,
                    const FillScratch& scratch, const int* halt, cudaStream_t stream)
    {
      const int rowWords = static_cast<int>(FillRowWords(extent.nx));
      FillArgs args{fixed,    extent, launch.radius, invH2, a,        b,
                    state,    progress, scratch,     halt,  rowWords, FillMaskWords(extent)};
      // No more blocks than the largest phase (a thread per voxel of MarkStates) can use.
      const size_t useful = (args.words * 32 + kFillThreads - 1) / kFillThreads;
      const dim3 grid(static_cast<unsigned>(std::min<size_t>(launch.blocks, useful)));
      void* parameters[] = {&args};
      CheckCuda(cudaLaunchCooperativeKernel(reinterpret_cast<const void*>(&FillKernel), grid,
                                            dim3(kFillThreads), parameters, 0, stream),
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
