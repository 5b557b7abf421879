#pragma once
// Plain launchers of the CUDA kernels, one group per source file: device pointers, sizes and
// a stream in, nothing of the engine's types beyond them, so the host class stays ordinary C++.
// All launches are asynchronous on `stream`; errors are checked at launch.
#include <cuda_runtime_api.h>

#include <array>
#include <cstddef>
#include <cstdint>

namespace disc
{
  namespace cuda
  {
    struct Extent
    {
      int nx = 0;
      int ny = 0;
      int nz = 0;

      size_t Count() const
      {
        return static_cast<size_t>(nx) * ny * nz;
      }
    };

    // The three components of a field read from one set of buffers and written to another
    // (the back end's two slot sets; in and out may be the same where a kernel allows it).
    struct FieldPair
    {
      const float* in[3];
      float* out[3];
    };

    // Fill states (uint16 per voxel), written with the coefficients: outside the valid mask,
    // known from the start, or unknown (masked). The fill reads them and keeps its progress
    // in the bit masks of FillScratch.
    constexpr uint16_t kFillOutside = 0;
    constexpr uint16_t kFillKnown = 1;
    constexpr uint16_t kFillUnknown = 0xFFFF;

    struct FillPassCount
    {
      unsigned long long unknown;  // voxels still unknown after the pass
      unsigned long long filled;   // voxels the pass filled
    };

    // The fill's counters on the device, zeroed as each iteration starts. Pass p
    // counts into pass[p % 3] (pass 0 is the mask), reads pass[(p - 1) % 3] to decide whether
    // to run, and clears pass[(p + 1) % 3] for the next one.
    struct FillProgress
    {
      FillPassCount pass[3];
      unsigned long long masked;    // voxels the mask rejected
      unsigned long long unfilled;  // voxels no pass reached (a = 1, b = 0 stay)
      int passes;                   // passes run
    };

    // The fill's bit masks: one bit per voxel, bit x % 32 of word x / 32 of each (y, z) row.
    inline size_t FillRowWords(int nx)
    {
      return (static_cast<size_t>(nx) + 31) / 32;
    }

    inline size_t FillMaskWords(const Extent& e)
    {
      return FillRowWords(e.nx) * e.ny * e.nz;
    }

    // Device memory of the fill, sized for the largest level: the two known masks (known
    // before pass p is known[p % 2]), the unknown mask (FillMaskWords each) and the list of
    // the voxels one pass fills (a voxel index each, up to Extent::Count).
    struct FillScratch
    {
      uint32_t* known[2];
      uint32_t* unknown;
      uint32_t* frontier;
    };

    // The cooperative launch of the fill, sized once per back end and fill radius: as many
    // blocks as are resident together.
    struct FillLaunch
    {
      int3 radius;
      int blocks = 0;
    };

    // One iteration's sums, as the device records them for the host.
    struct IterationSums
    {
      double sumUpdate;
      double sumField;
      double sumA;
      double sumB;
      double masked;
      double unfilled;
      int fillPasses;
    };

    // Indices into the back end's device sums.
    enum SumIndex
    {
      Sum_Update,
      Sum_Field,
      Sum_A,
      Sum_B,
      Sum_Valid,
      Sum_MeanFixed,
      Sum_MeanMoving,
      Sum_MeanCount,
      Sum_Count
    };

    // Every kernel of the iteration takes `halt` (a device flag, may be null) and does nothing
    // while it is set: a batch of queued iterations then ends where the stopping rule fired.

    // Reductions.cu -----------------------------------------------------------------------
    // sums[0] += sum of fixed, sums[1] += sum of moving, sums[2] += count, over valid voxels.
    void LaunchValidSums(const float* fixed, const float* moving, const uint8_t* valid,
                         size_t count, double* sums, cudaStream_t stream);
    void LaunchAddConstant(float* image, size_t count, float delta, cudaStream_t stream);
    void LaunchSetConstant(float* image, size_t count, float value, cudaStream_t stream);
    // Appends to `ratios` (counter `ratioCount`) the a = STD(M)/STD(S) of every valid voxel
    // whose patch is textured in M (PatchTextured) and not degenerate, in no particular order.
    void LaunchPatchRatios(const float* fixed, const float* moving, const uint8_t* valid,
                           Extent extent, std::array<int, 3> radius, float* ratios,
                           unsigned long long* ratioCount, cudaStream_t stream);
    // Sorts `count` floats ascending (CUB radix sort), ping-ponging between `keys` and
    // `alternate`; returns the one that holds the result. The scratch is a few kB.
    size_t SortScratchBytes(size_t count);
    float* LaunchSort(float* keys, float* alternate, size_t count, void* scratch,
                      size_t scratchBytes, cudaStream_t stream);

    // Pyramid.cu -------------------------------------------------------------------------
    void LaunchDownsample(const float* fullFixed, const float* fullMoving,
                          const uint8_t* fullValid, Extent full, int shrink, float* fixed,
                          float* moving, uint8_t* valid, Extent level, double* validCount,
                          cudaStream_t stream);
    void LaunchCountValid(const uint8_t* valid, size_t count, double* validCount,
                          cudaStream_t stream);
    // field.in on the coarse extent, field.out on the fine one.
    void LaunchUpsampleField(FieldPair field, Extent coarseExtent, int coarseShrink,
                             Extent fineExtent, int fineShrink, cudaStream_t stream);

    // Warp.cu ----------------------------------------------------------------------------
    void LaunchWarp(const float* moving, const float* const field[3], Extent extent,
                    std::array<float, 3> inverseSpacing, float* warped, const int* halt,
                    cudaStream_t stream);

    // IntensityCorrection.cu -------------------------------------------------------------
    // Eqs. 3-7: patch moments of W and S over valid voxels, a, b and the mask; masked voxels
    // get a = 1, b = 0 and state unknown; progress->pass[0].unknown counts them.
    void LaunchCoefficients(const float* fixed, const float* warped, const uint8_t* valid,
                            Extent extent, std::array<int, 3> patchRadius, float hu0,
                            float aMin, float aMax, float* a, float* b, uint16_t* state,
                            FillProgress* progress, const int* halt, cudaStream_t stream);
    // Eqs. 8-10: every Jacobi pass of the fill in one cooperative launch, passes separated by
    // grid-wide barriers, until no voxel is unknown or a pass fills none; then records
    // masked, unfilled and passes in `progress`. Needs fillRadius[0] <= 32.
    FillLaunch PrepareFill(std::array<int, 3> fillRadius);
    void LaunchFill(const FillLaunch& launch, const float* fixed, Extent extent, float invH2,
                    float* a, float* b, const uint16_t* state, FillProgress* progress,
                    const FillScratch& scratch, const int* halt, cudaStream_t stream);
    // S' = a S + b on valid voxels (S elsewhere); sums[0] += sum a, sums[1] += sum b (valid).
    void LaunchApplyCorrection(const float* fixed, const float* a, const float* b,
                               const uint8_t* valid, size_t count, float* corrected,
                               double* sums, const int* halt, cudaStream_t stream);

    // DemonsForce.cu ---------------------------------------------------------------------
    // Eq. 1 on valid voxels (no force where |W - S| < minDifference): out = in + du, out = in
    // elsewhere; sums[0] += sum |du|, sums[1] += sum |in| (valid voxels).
    void LaunchDemonsUpdate(const float* fixed, const float* warped, const uint8_t* valid,
                            Extent extent, std::array<float, 3> spacing, float invK,
                            int forceType, float minDifference, FieldPair field, double* sums,
                            const int* halt, cudaStream_t stream);

    // Smoothing.cu -----------------------------------------------------------------------
    constexpr int kMaxGaussianTaps = 63;
    // out(x) = sum_t w[t] in(clamp(x + t - r)) along `axis` for the three components,
    // r = taps / 2, `weights` on the device; in and out must differ.
    void LaunchConvolve(FieldPair field, Extent extent, int axis, const float* weights,
                        int taps, const int* halt, cudaStream_t stream);

    // IterationRecord.cu -----------------------------------------------------------------
    // Starts an iteration: sums[0 .. count) and *fill to zero (halt-gated, so the last
    // iteration's values survive a batch that stopped early).
    void LaunchClearIteration(double* sums, int count, FillProgress* fill, const int* halt,
                              cudaStream_t stream);
    // Ends an iteration of a batch: records the sums and the fill's counters in
    // records[index], index = *ran, increments *ran, stores l in history[window + index]
    // (history[0 .. window) holds the level's l before the batch, NaN where missing) and sets
    // *halt when the stopping rule fires.
    void LaunchFinishIteration(const double* sums, const FillProgress* fill, int window,
                               double epsilon, double relative, double* history,
                               IterationSums* records, int* ran, int* halt, cudaStream_t stream);
  }
}
