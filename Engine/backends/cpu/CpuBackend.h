#pragma once
// The CPU back end: every step of IBackend on host memory, parallel over lines/voxels.
#include "../IBackend.h"
#include "CpuLevel.h"

namespace disc
{
  class CpuBackend : public IBackend
  {
  public:
    explicit CpuBackend(int threads);

    std::string Name() const override;
    void SetInputs(const Image& fixed, const Image& moving, const Mask& valid) override;
    std::array<double, 2> ValidMeans() override;
    void ShiftFixed(float delta) override;
    double MedianPatchRatio(const std::array<int, 3>& patchRadius) override;
    void BeginLevel(const Geometry& grid, int shrink) override;
    void WarpMoving() override;
    void CorrectIntensity(const CorrectionSettings& settings) override;
    void UpdateField(ForceType force, bool corrected, float minDifference) override;
    void SmoothField(double sigmaVoxels) override;
    IterationStats ReadStats() override;
    DisplacementField DownloadField() override;
    Image DownloadWarped() override;
    Image DownloadCorrected() override;
    Image DownloadA() override;
    Image DownloadB() override;

  private:
    Image ToImage(const std::vector<float>& voxels) const;

    int threads_;
    Geometry fullGrid_;
    std::vector<float> fullFixed_;
    std::vector<float> fullMoving_;
    std::vector<uint8_t> fullValid_;
    CpuLevel level_;
    // The full-resolution level median(a) was computed on, kept for level 0: first touches of
    // fresh memory (page faults) cost more than the work on it.
    CpuLevel spareFull_;
  };
}
