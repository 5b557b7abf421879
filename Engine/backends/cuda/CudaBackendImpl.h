#pragma once
// The CUDA twin of CpuBackend. Device memory is allocated once, in SetInputs, for the largest
// level and reused by every level; nothing is allocated inside the iteration loop. Iterations
// run in batches (RunIterations): queued without a host wait, the stopping rule evaluated on
// the device, and with `captureGraphs` each level's iteration replayed as one CUDA graph.
#include "../IBackend.h"
#include "CudaGraph.h"
#include "DeviceBuffer.h"
#include "HostImageStock.h"
#include "Launchers.cuh"
#include "PinnedBuffer.h"

#include "../../Log.h"

#include <array>
#include <vector>

namespace disc
{
  class CudaBackend : public IBackend
  {
  public:
    CudaBackend(const LogSink& log, bool captureGraphs);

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
    std::vector<IterationStats> RunIterations(const IterationSettings& settings, int count,
                                              const std::vector<double>& recentL) override;
    void ExpectDownloads(const DownloadSet& downloads) override;
    DisplacementField DownloadField() override;
    Image DownloadWarped() override;
    Image DownloadCorrected() override;
    Image DownloadA() override;
    Image DownloadB() override;

  private:
    void RequireInputs(const char* step) const;
    void RequireLevel(const char* step) const;

    // The steps of BeginLevel.
    void SetLevelGrid(const Geometry& grid, int shrink);  // and the level's counters reset
    void SelectLevelImages();  // full resolution, or block averages of it; the valid count
    void CarryField(const cuda::Extent& previous, int previousShrink);  // upsampled or zero
    void ResetIterationImages();  // a = 1, b = 0, W = S' = 0
    double ReadValidCount();

    // The steps of RunIterations.
    static int SwapsPerIteration(const IterationSettings& settings);
    void PrepareBatch(const IterationSettings& settings, const std::vector<double>& recentL);
    bool GraphFits(const IterationSettings& settings) const;
    bool PrepareGraph(const IterationSettings& settings);  // true: replay graph_ for the batch
    std::vector<IterationStats> CollectBatch(int batch, int swapsPerIteration);

    void PrepareGaussian(double sigmaVoxels);
    void PrepareFill(const std::array<int, 3>& fillRadius);
    cuda::FillScratch FillBuffers() const;
    void EnqueueIteration(const IterationSettings& settings);
    float* Field(int component) const;       // the current field
    float* OtherField(int component) const;  // the slot set the next step writes
    cuda::FieldPair CurrentToOther() const;  // for a step that reads one set, writes the other
    std::vector<float> HostImage();  // prepared by hostImages_ at full resolution, else empty
    Image DownloadImage(const float* device);

    LogSink log_;
    CudaStream stream_;

    // Full-resolution inputs (the fixed image after the global shift).
    Geometry fullGrid_;
    cuda::Extent full_;
    DeviceBuffer<float> fullFixed_;
    DeviceBuffer<float> fullMoving_;
    DeviceBuffer<uint8_t> fullValid_;

    // Images of a coarse level (shrink >= 2); level 0 uses the full-resolution buffers.
    DeviceBuffer<float> coarseFixed_;
    DeviceBuffer<float> coarseMoving_;
    DeviceBuffer<uint8_t> coarseValid_;

    // The current level.
    Geometry grid_;
    cuda::Extent extent_;
    int shrink_ = 0;
    float invK_ = 1;
    const float* fixed_ = nullptr;
    const float* moving_ = nullptr;
    const uint8_t* valid_ = nullptr;
    bool hasCorrection_ = false;

    // Per-voxel buffers of an iteration, sized for the full grid.
    DeviceBuffer<float> warped_;
    DeviceBuffer<float> corrected_;
    DeviceBuffer<float> a_;
    DeviceBuffer<float> b_;
    DeviceBuffer<uint16_t> fillState_;
    // cuda::FillScratch: its three bit masks, and its list (32-bit voxel indices suffice:
    // 2^32 voxels would need over 200 GB here).
    DeviceBuffer<uint32_t> fillMasks_;
    DeviceBuffer<uint32_t> fillFrontier_;
    // Two sets of three slots for the field components: the demons update writes the other
    // set and each smoothing axis alternates, so an iteration ends in the set it began in.
    std::array<DeviceBuffer<float>, 6> fieldSlots_;
    int fieldSet_ = 0;

    // Reductions, the fill's counters and the batch of iterations.
    DeviceBuffer<double> sums_;
    PinnedBuffer<double> hostSums_;
    DeviceBuffer<cuda::FillProgress> fill_;
    PinnedBuffer<cuda::FillProgress> hostFill_;
    cuda::FillLaunch fillLaunch_;
    std::array<int, 3> fillRadius_{{-1, -1, -1}};
    DeviceBuffer<int> halt_;
    DeviceBuffer<int> ran_;
    PinnedBuffer<int> hostRan_;
    DeviceBuffer<double> history_;
    DeviceBuffer<cuda::IterationSums> records_;
    PinnedBuffer<cuda::IterationSums> hostRecords_;

    // One iteration of the current level as a graph, for the settings it was captured with.
    bool captureGraphs_;
    CudaGraph graph_;
    IterationSettings graphSettings_;
    int graphSet_ = 0;  // the field's slot set when it was captured

    std::vector<float> gaussian_;
    DeviceBuffer<float> gaussianWeights_;
    double gaussianSigma_ = -1;

    double validCount_ = 0;  // valid voxels of the current level

    DownloadSet downloads_;
    HostImageStock hostImages_;
  };
}
