#pragma once
// The steps of one DISC / demons iteration, implemented by a CPU back end and its CUDA twin.
// The driver (Registration.cpp) owns the loop, the pyramid schedule and the stopping rule; a
// back end owns the images of the current level and runs each step on them. Data stays in the
// back end (on the device for CUDA) from SetInputs to the downloads; ReadStats copies a few
// scalars only. Both back ends evaluate the per-voxel formulas of PointwiseMath.h, so they
// differ by float reassociation only.
#include "../Params.h"
#include "../Volume.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace disc
{
  struct CorrectionSettings
  {
    std::array<int, 3> patchRadius{{1, 1, 1}};
    std::array<int, 3> fillRadius{{3, 3, 1}};
    float fillH = 50;
    float hu0 = 100;
    float aMin = 0.5f;
    float aMax = 1.5f;
  };

  // Sums over the valid voxels of the current level, for the iteration just run.
  struct IterationStats
  {
    double sumUpdate = 0;   // sum |dr| of this iteration's update
    double sumField = 0;    // sum |r| of the field before this update
    double sumA = 0;        // sum of a after the fill (DISC only)
    double sumB = 0;        // sum of b after the fill (DISC only)
    double validCount = 0;  // valid voxels of the level
    double maskedCount = 0; // voxels the mask xi rejected before the fill (DISC only)
    double unfilledCount = 0; // masked voxels no fill pass reached: a = 1, b = 0 (DISC only)
    int fillPasses = 0;     // fill passes run (DISC only)
  };

  // One iteration as the driver resolved it, and the level's stopping rule.
  struct IterationSettings
  {
    bool correct = false;  // DISC: CorrectIntensity before the update, which then uses S'
    CorrectionSettings correction;
    ForceType force = ForceType::Double;
    float minDifference = 1;
    double smoothingSigma = 3;
    int stopWindow = 10;
    double stopEpsilon = 1e-4;
    double stopRelative = 0;
  };

  // The results a caller downloads after the last level (IBackend::ExpectDownloads).
  struct DownloadSet
  {
    bool field = true;
    bool warped = true;
    bool corrected = true;
    bool maps = true;  // a and b
  };

  class IBackend
  {
  public:
    virtual ~IBackend() = default;

    virtual std::string Name() const = 0;  // "cpu" or "cuda"

    // Full-resolution inputs on one grid: the CBCT (static), the CT resampled onto that grid
    // (moving), and the voxels where both have data. Kept until the back end is destroyed.
    virtual void SetInputs(const Image& fixed, const Image& moving, const Mask& valid) = 0;

    // Full resolution, before DIR: the means of fixed and moving over valid voxels
    // (first, second); adding a constant to every voxel of the fixed image; and the median
    // of a = STD(M)/STD(S) over valid voxels whose patches are textured in both images
    // (PatchTextured: a flat CT patch, such as air clamped to -1024, says nothing about the
    // CBCT's contrast); the lower median, element (n - 1) / 2 in sorted order; NaN if none.
    virtual std::array<double, 2> ValidMeans() = 0;
    virtual void ShiftFixed(float delta) = 0;
    virtual double MedianPatchRatio(const std::array<int, 3>& patchRadius) = 0;

    // Makes `grid` (Pyramid::LevelGeometry of the full grid for `shrink`) the current level:
    // block averages (the CBCT over the valid voxels of the block when there are any), the mask
    // by CoarseVoxelValid, and the field of the previous level sampled at CoarseCoordinate
    // (zero for the first level).
    virtual void BeginLevel(const Geometry& grid, int shrink) = 0;

    // The steps of one iteration, in this order.
    virtual void WarpMoving() = 0;                                  // W(x) = M(x + u(x))
    virtual void CorrectIntensity(const CorrectionSettings& s) = 0; // a, b, xi, fill, S' = aS + b
    // u += du on valid voxels; no force where |W - S| < minDifference.
    virtual void UpdateField(ForceType force, bool corrected, float minDifference) = 0;
    virtual void SmoothField(double sigmaVoxels) = 0;               // separable Gaussian of u
    virtual IterationStats ReadStats() = 0;

    // Runs iterations of the current level, the steps above in order, and returns their
    // stats: at least one, at most `count`, and none after the one at which the stopping rule
    // fires (StoppingRule.h, continuing `recentL`, the level's last stopWindow values of l).
    // This default runs one iteration. The CUDA back end queues a batch and evaluates the
    // rule on the device, so that the host waits once per batch instead of per iteration.
    virtual std::vector<IterationStats> RunIterations(const IterationSettings& settings,
                                                      int count,
                                                      const std::vector<double>& recentL);

    // A hint, given before the first BeginLevel: which results will be downloaded at full
    // resolution, so that a back end can prepare their host memory while the levels run
    // (every download works without it; the default prepares nothing).
    virtual void ExpectDownloads(const DownloadSet&) {}

    // Results on the current level's grid (full resolution after the last level).
    virtual DisplacementField DownloadField() = 0;   // components along the image axes, mm
    virtual Image DownloadWarped() = 0;              // W of the last WarpMoving
    virtual Image DownloadCorrected() = 0;           // S' where valid, the (shifted) S elsewhere
    virtual Image DownloadA() = 0;                   // a where valid, 1 elsewhere
    virtual Image DownloadB() = 0;                   // b where valid, 0 elsewhere

  protected:
    // The steps of one iteration, in their order, as `settings` asks for them.
    void RunSteps(const IterationSettings& settings);
  };

  std::unique_ptr<IBackend> CreateCpuBackend(int threads = 0);  // 0 = all hardware threads
}
