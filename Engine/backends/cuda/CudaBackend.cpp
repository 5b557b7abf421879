#include "CudaBackendImpl.h"

#include "../../Exception.h"
#include "../../GaussianKernel.h"
#include "../../PointwiseMath.h"
#include "../../Pyramid.h"
#include "CudaBackend.h"
#include "StagedCopy.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace disc
{
  namespace
  {
    // Iterations queued between two host waits: long enough to hide the launches of a coarse
    // level, short enough that cancelling and progress stay prompt on a large grid.
    constexpr int kMaxBatch = 32;

    cuda::Extent ExtentOf(const Geometry& g)
    {
      return cuda::Extent{g.size[0], g.size[1], g.size[2]};
    }

    bool SameSettings(const IterationSettings& x, const IterationSettings& y)
    {
      const CorrectionSettings& cx = x.correction;
      const CorrectionSettings& cy = y.correction;
      return x.correct == y.correct && x.force == y.force &&
             x.minDifference == y.minDifference && x.smoothingSigma == y.smoothingSigma &&
             x.stopWindow == y.stopWindow && x.stopEpsilon == y.stopEpsilon &&
             x.stopRelative == y.stopRelative &&
             cx.patchRadius == cy.patchRadius && cx.fillRadius == cy.fillRadius &&
             cx.fillH == cy.fillH && cx.hu0 == cy.hu0 && cx.aMin == cy.aMin &&
             cx.aMax == cy.aMax;
    }

    IterationStats ToStats(const cuda::IterationSums& sums, double validCount)
    {
      IterationStats stats;
      stats.sumUpdate = sums.sumUpdate;
      stats.sumField = sums.sumField;
      stats.sumA = sums.sumA;
      stats.sumB = sums.sumB;
      stats.validCount = validCount;
      stats.maskedCount = sums.masked;
      stats.unfilledCount = sums.unfilled;
      stats.fillPasses = sums.fillPasses;
      return stats;
    }
  }

  CudaBackend::CudaBackend(const LogSink& log, bool captureGraphs) :
    log_(log),
    sums_(cuda::Sum_Count),
    hostSums_(cuda::Sum_Count),
    fill_(1),
    hostFill_(1),
    halt_(1),
    ran_(1),
    hostRan_(1),
    records_(kMaxBatch),
    hostRecords_(kMaxBatch),
    captureGraphs_(captureGraphs),
    gaussianWeights_(cuda::kMaxGaussianTaps)
  {
  }

  std::string CudaBackend::Name() const
  {
    return "cuda";
  }

  void CudaBackend::RequireInputs(const char* step) const
  {
    if (full_.Count() == 0)
    {
      throw Exception(ErrorKind::Internal, std::string("CUDA back end: ") + step +
                                             " called before SetInputs");
    }
  }

  void CudaBackend::RequireLevel(const char* step) const
  {
    if (shrink_ == 0)
    {
      throw Exception(ErrorKind::Internal, std::string("CUDA back end: ") + step +
                                             " called before BeginLevel");
    }
  }

  float* CudaBackend::Field(int component) const
  {
    return fieldSlots_[3 * fieldSet_ + component].Get();
  }

  float* CudaBackend::OtherField(int component) const
  {
    return fieldSlots_[3 * (1 - fieldSet_) + component].Get();
  }

  cuda::FieldPair CudaBackend::CurrentToOther() const
  {
    return cuda::FieldPair{{Field(0), Field(1), Field(2)},
                           {OtherField(0), OtherField(1), OtherField(2)}};
  }

  void CudaBackend::SetInputs(const Image& fixed, const Image& moving, const Mask& valid)
  {
    // The memory check comes first: it depends on the grid alone.
    const size_t n = fixed.geometry.VoxelCount();
    size_t freeBytes = 0, totalBytes = 0;
    CheckCuda(cudaMemGetInfo(&freeBytes, &totalBytes), "cudaMemGetInfo");
    const size_t needed = CudaDeviceBytesNeeded(fixed.geometry);
    if (needed > freeBytes)
    {
      throw Exception(ErrorKind::Device,
                      "not enough GPU memory: the CUDA back end needs " +
                        std::to_string(needed >> 20) + " MiB for " + std::to_string(n) +
                        " voxels, the device has " + std::to_string(freeBytes >> 20) +
                        " MiB free of " + std::to_string(totalBytes >> 20) + " MiB");
    }
    if (n == 0 || fixed.voxels.size() != n || moving.voxels.size() != n ||
        valid.voxels.size() != n)
    {
      throw Exception(ErrorKind::Internal, "CUDA back end: inputs of different sizes");
    }

    fullGrid_ = fixed.geometry;
    full_ = ExtentOf(fullGrid_);
    shrink_ = 0;
    fullFixed_.Allocate(n);
    fullMoving_.Allocate(n);
    fullValid_.Allocate(n);
    const size_t coarse = LevelGeometry(fullGrid_, 2).VoxelCount();
    coarseFixed_.Allocate(coarse);
    coarseMoving_.Allocate(coarse);
    coarseValid_.Allocate(coarse);
    for (auto* buffer : {&warped_, &corrected_, &a_, &b_})
    {
      buffer->Allocate(n);
    }
    fillState_.Allocate(n);
    fillMasks_.Allocate(3 * cuda::FillMaskWords(full_));
    fillFrontier_.Allocate(n);
    for (auto& slot : fieldSlots_)
    {
      slot.Allocate(n);
    }

    cudaStream_t s = stream_.Get();
    cuda::UploadStaged(fullFixed_.Get(), fixed.voxels.data(), n * sizeof(float), s);
    cuda::UploadStaged(fullMoving_.Get(), moving.voxels.data(), n * sizeof(float), s);
    cuda::UploadStaged(fullValid_.Get(), valid.voxels.data(), n, s);
    stream_.Synchronize("upload of the inputs");
  }

  std::array<double, 2> CudaBackend::ValidMeans()
  {
    RequireInputs("ValidMeans");
    cudaStream_t s = stream_.Get();
    CheckCuda(cudaMemsetAsync(sums_.Get() + cuda::Sum_MeanFixed, 0, 3 * sizeof(double), s),
              "cudaMemsetAsync");
    cuda::LaunchValidSums(fullFixed_.Get(), fullMoving_.Get(), fullValid_.Get(), full_.Count(),
                          sums_.Get() + cuda::Sum_MeanFixed, s);
    CheckCuda(cudaMemcpyAsync(hostSums_.Get() + cuda::Sum_MeanFixed,
                              sums_.Get() + cuda::Sum_MeanFixed,
                              3 * sizeof(double), cudaMemcpyDeviceToHost, s),
              "download of the means");
    stream_.Synchronize("ValidMeans");
    const double count = hostSums_[cuda::Sum_MeanCount];
    if (count == 0)
    {
      return {{NAN, NAN}};
    }
    return {{hostSums_[cuda::Sum_MeanFixed] / count, hostSums_[cuda::Sum_MeanMoving] / count}};
  }

  void CudaBackend::ShiftFixed(float delta)
  {
    RequireInputs("ShiftFixed");
    cuda::LaunchAddConstant(fullFixed_.Get(), full_.Count(), delta, stream_.Get());
  }

  double CudaBackend::MedianPatchRatio(const std::array<int, 3>& patchRadius)
  {
    RequireInputs("MedianPatchRatio");
    // a_ and b_ hold the ratios and the sort's second buffer: nothing else is in them yet.
    cudaStream_t s = stream_.Get();
    DeviceBuffer<unsigned long long> counter(1);
    counter.Zero(1, s);
    cuda::LaunchPatchRatios(fullFixed_.Get(), fullMoving_.Get(), fullValid_.Get(), full_,
                            patchRadius, a_.Get(), counter.Get(), s);
    unsigned long long count = 0;
    counter.Download(&count, 1, s);
    stream_.Synchronize("patch ratios");
    if (count == 0)
    {
      return NAN;
    }
    const size_t scratchBytes = cuda::SortScratchBytes(count);
    DeviceBuffer<unsigned char> scratch(scratchBytes);
    const float* sorted =
      cuda::LaunchSort(a_.Get(), b_.Get(), count, scratch.Get(), scratchBytes, s);
    float median = 0;
    CheckCuda(cudaMemcpyAsync(&median, sorted + (count - 1) / 2, sizeof(float),
                              cudaMemcpyDeviceToHost, s),
              "download of the median");
    stream_.Synchronize("median of the patch ratios");
    return median;
  }

  void CudaBackend::BeginLevel(const Geometry& grid, int shrink)
  {
    RequireInputs("BeginLevel");
    if (grid.VoxelCount() > full_.Count())
    {
      throw Exception(ErrorKind::Internal, "CUDA back end: level larger than the input grid");
    }
    const cuda::Extent previous = extent_;
    const int previousShrink = shrink_;
    if (previousShrink == 0)
    {
      // The first level: the host memory of the final downloads is prepared while it runs.
      const DownloadSet& d = downloads_;
      hostImages_.Start(full_.Count(), 3 * d.field + d.warped + d.corrected + 2 * d.maps);
    }
    SetLevelGrid(grid, shrink);
    SelectLevelImages();
    CarryField(previous, previousShrink);
    ResetIterationImages();
    validCount_ = ReadValidCount();
  }

  void CudaBackend::SetLevelGrid(const Geometry& grid, int shrink)
  {
    grid_ = grid;
    extent_ = ExtentOf(grid);
    shrink_ = shrink;
    invK_ = InverseDemonsNormaliser(grid.spacing[0], grid.spacing[1], grid.spacing[2]);
    // A new level starts with no iteration sums (as the CPU's fresh level) and a new count.
    cudaStream_t s = stream_.Get();
    CheckCuda(cudaMemsetAsync(sums_.Get(), 0, (cuda::Sum_Valid + 1) * sizeof(double), s),
              "cudaMemsetAsync");
    fill_.Zero(1, s);
    halt_.Zero(1, s);
    graph_.Reset();
  }

  void CudaBackend::SelectLevelImages()
  {
    const size_t n = extent_.Count();
    cudaStream_t s = stream_.Get();
    if (shrink_ == 1)
    {
      fixed_ = fullFixed_.Get();
      moving_ = fullMoving_.Get();
      valid_ = fullValid_.Get();
      cuda::LaunchCountValid(valid_, n, sums_.Get() + cuda::Sum_Valid, s);
      return;
    }
    coarseFixed_.Allocate(n);
    coarseMoving_.Allocate(n);
    coarseValid_.Allocate(n);
    cuda::LaunchDownsample(fullFixed_.Get(), fullMoving_.Get(), fullValid_.Get(), full_, shrink_,
                           coarseFixed_.Get(), coarseMoving_.Get(), coarseValid_.Get(), extent_,
                           sums_.Get() + cuda::Sum_Valid, s);
    fixed_ = coarseFixed_.Get();
    moving_ = coarseMoving_.Get();
    valid_ = coarseValid_.Get();
  }

  void CudaBackend::CarryField(const cuda::Extent& previous, int previousShrink)
  {
    cudaStream_t s = stream_.Get();
    if (previousShrink > 0)
    {
      // The coarser level's field, still in the current set, sampled into the other one.
      cuda::LaunchUpsampleField(CurrentToOther(), previous, previousShrink, extent_, shrink_, s);
      fieldSet_ = 1 - fieldSet_;
      return;
    }
    for (int c = 0; c < 3; c++)
    {
      CheckCuda(cudaMemsetAsync(Field(c), 0, extent_.Count() * sizeof(float), s),
                "cudaMemsetAsync");
    }
  }

  void CudaBackend::ResetIterationImages()
  {
    const size_t n = extent_.Count();
    cudaStream_t s = stream_.Get();
    cuda::LaunchSetConstant(a_.Get(), n, 1.0f, s);
    b_.Zero(n, s);
    warped_.Zero(n, s);
    corrected_.Zero(n, s);
    hasCorrection_ = false;
  }

  double CudaBackend::ReadValidCount()
  {
    cudaStream_t s = stream_.Get();
    CheckCuda(cudaMemcpyAsync(hostSums_.Get() + cuda::Sum_Valid,
                              sums_.Get() + cuda::Sum_Valid, sizeof(double),
                              cudaMemcpyDeviceToHost, s),
              "download of the valid count");
    stream_.Synchronize("BeginLevel");
    return hostSums_[cuda::Sum_Valid];
  }

  void CudaBackend::WarpMoving()
  {
    RequireLevel("WarpMoving");
    cudaStream_t s = stream_.Get();
    cuda::LaunchClearIteration(sums_.Get(), cuda::Sum_Valid, fill_.Get(), halt_.Get(), s);
    const float* field[3] = {Field(0), Field(1), Field(2)};
    const std::array<float, 3> inverse = {{static_cast<float>(1.0 / grid_.spacing[0]),
                                           static_cast<float>(1.0 / grid_.spacing[1]),
                                           static_cast<float>(1.0 / grid_.spacing[2])}};
    cuda::LaunchWarp(moving_, field, extent_, inverse, warped_.Get(), halt_.Get(), s);
  }

  cuda::FillScratch CudaBackend::FillBuffers() const
  {
    const size_t words = cuda::FillMaskWords(full_);
    uint32_t* masks = fillMasks_.Get();
    return cuda::FillScratch{{masks, masks + words}, masks + 2 * words, fillFrontier_.Get()};
  }

  void CudaBackend::PrepareFill(const std::array<int, 3>& fillRadius)
  {
    if (fillRadius != fillRadius_)
    {
      fillLaunch_ = cuda::PrepareFill(fillRadius);
      fillRadius_ = fillRadius;
    }
  }

  void CudaBackend::CorrectIntensity(const CorrectionSettings& settings)
  {
    RequireLevel("CorrectIntensity");
    PrepareFill(settings.fillRadius);
    cudaStream_t s = stream_.Get();
    cuda::LaunchCoefficients(fixed_, warped_.Get(), valid_, extent_, settings.patchRadius,
                             settings.hu0, settings.aMin, settings.aMax, a_.Get(), b_.Get(),
                             fillState_.Get(), fill_.Get(), halt_.Get(), s);
    cuda::LaunchFill(fillLaunch_, fixed_, extent_, 1.0f / (settings.fillH * settings.fillH),
                     a_.Get(), b_.Get(), fillState_.Get(), fill_.Get(), FillBuffers(),
                     halt_.Get(), s);
    cuda::LaunchApplyCorrection(fixed_, a_.Get(), b_.Get(), valid_, extent_.Count(),
                                corrected_.Get(), sums_.Get() + cuda::Sum_A, halt_.Get(), s);
    hasCorrection_ = true;
  }

  void CudaBackend::UpdateField(ForceType force, bool corrected, float minDifference)
  {
    RequireLevel("UpdateField");
    const cuda::FieldPair field = CurrentToOther();
    const std::array<float, 3> spacing = {{static_cast<float>(grid_.spacing[0]),
                                           static_cast<float>(grid_.spacing[1]),
                                           static_cast<float>(grid_.spacing[2])}};
    cuda::LaunchDemonsUpdate(corrected ? corrected_.Get() : fixed_, warped_.Get(), valid_,
                             extent_, spacing, invK_, static_cast<int>(force), minDifference, field,
                             sums_.Get() + cuda::Sum_Update, halt_.Get(), stream_.Get());
    fieldSet_ = 1 - fieldSet_;
  }

  void CudaBackend::PrepareGaussian(double sigmaVoxels)
  {
    if (sigmaVoxels != gaussianSigma_)
    {
      gaussian_ = GaussianKernel(sigmaVoxels);
      if (gaussian_.size() > static_cast<size_t>(cuda::kMaxGaussianTaps))
      {
        throw Exception(ErrorKind::BadParameter, "CUDA back end: smoothing sigma too large");
      }
      gaussianWeights_.Upload(gaussian_.data(), gaussian_.size(), stream_.Get());
      gaussianSigma_ = sigmaVoxels;
    }
  }

  void CudaBackend::SmoothField(double sigmaVoxels)
  {
    RequireLevel("SmoothField");
    if (sigmaVoxels <= 0)
    {
      return;
    }
    PrepareGaussian(sigmaVoxels);
    const int taps = static_cast<int>(gaussian_.size());
    for (int axis = 0; axis < 3; axis++)
    {
      const cuda::FieldPair field = CurrentToOther();
      cuda::LaunchConvolve(field, extent_, axis, gaussianWeights_.Get(), taps, halt_.Get(),
                           stream_.Get());
      fieldSet_ = 1 - fieldSet_;
    }
  }

  IterationStats CudaBackend::ReadStats()
  {
    RequireLevel("ReadStats");
    cudaStream_t s = stream_.Get();
    CheckCuda(cudaMemcpyAsync(hostSums_.Get(), sums_.Get(), cuda::Sum_Valid * sizeof(double),
                              cudaMemcpyDeviceToHost, s),
              "download of the iteration sums");
    fill_.Download(hostFill_.Get(), 1, s);
    stream_.Synchronize("ReadStats");
    const cuda::FillProgress& fill = hostFill_[0];
    const cuda::IterationSums sums{hostSums_[cuda::Sum_Update], hostSums_[cuda::Sum_Field],
                                   hostSums_[cuda::Sum_A], hostSums_[cuda::Sum_B],
                                   static_cast<double>(fill.masked),
                                   static_cast<double>(fill.unfilled), fill.passes};
    return ToStats(sums, validCount_);
  }

  void CudaBackend::EnqueueIteration(const IterationSettings& settings)
  {
    RunSteps(settings);
    cuda::LaunchFinishIteration(sums_.Get(), fill_.Get(), settings.stopWindow,
                                settings.stopEpsilon, settings.stopRelative, history_.Get(),
                                records_.Get(), ran_.Get(), halt_.Get(), stream_.Get());
  }

  std::vector<IterationStats> CudaBackend::RunIterations(const IterationSettings& settings,
                                                         int count,
                                                         const std::vector<double>& recentL)
  {
    RequireLevel("RunIterations");
    const int window = settings.stopWindow;
    if (count < 1 || window < 1 || recentL.size() != static_cast<size_t>(window))
    {
      throw Exception(ErrorKind::Internal, "CUDA back end: bad batch of iterations");
    }
    const int batch = std::min(count, kMaxBatch);
    PrepareBatch(settings, recentL);
    const bool replay = PrepareGraph(settings);
    for (int i = 0; i < batch; i++)
    {
      if (replay)
      {
        graph_.Launch(stream_.Get());
      }
      else
      {
        EnqueueIteration(settings);
      }
    }
    return CollectBatch(batch, SwapsPerIteration(settings));
  }

  int CudaBackend::SwapsPerIteration(const IterationSettings& settings)
  {
    // The host swaps the field's slot sets once per update and once per smoothing axis, also
    // for the iterations the device then skips; with smoothing that is four swaps, so an
    // iteration (and a graph of one) ends in the set it began in.
    return settings.smoothingSigma > 0 ? 4 : 1;
  }

  void CudaBackend::PrepareBatch(const IterationSettings& settings,
                                 const std::vector<double>& recentL)
  {
    const int window = settings.stopWindow;
    cudaStream_t s = stream_.Get();
    halt_.Zero(1, s);  // also after a batch that failed before it could clear it
    // Everything a graph refers to exists before it is captured.
    history_.Allocate(window + kMaxBatch);
    history_.Upload(recentL.data(), window, s);
    ran_.Zero(1, s);
    if (settings.correct)
    {
      PrepareFill(settings.correction.fillRadius);
    }
    if (settings.smoothingSigma > 0)
    {
      PrepareGaussian(settings.smoothingSigma);
    }
  }

  bool CudaBackend::GraphFits(const IterationSettings& settings) const
  {
    return graph_.Ready() && SameSettings(settings, graphSettings_) && fieldSet_ == graphSet_;
  }

  bool CudaBackend::PrepareGraph(const IterationSettings& settings)
  {
    if (!captureGraphs_ || SwapsPerIteration(settings) % 2 != 0)
    {
      return false;  // a graph of one iteration must end in the slot set it began in
    }
    if (GraphFits(settings))
    {
      return true;
    }
    std::string reason;
    const int set = fieldSet_;
    const bool captured =
      graph_.Capture(stream_.Get(), [&]() { EnqueueIteration(settings); }, reason);
    fieldSet_ = set;
    if (captured)
    {
      graphSettings_ = settings;
      graphSet_ = set;
      return true;
    }
    captureGraphs_ = false;
    if (log_)
    {
      log_(LogLevel::Warning,
           "CUDA back end: iterations are launched one by one (graph capture failed: " + reason +
             ")");
    }
    return false;
  }

  std::vector<IterationStats> CudaBackend::CollectBatch(int batch, int swapsPerIteration)
  {
    cudaStream_t s = stream_.Get();
    records_.Download(hostRecords_.Get(), batch, s);
    ran_.Download(hostRan_.Get(), 1, s);
    halt_.Zero(1, s);  // the steps run again outside batches
    stream_.Synchronize("a batch of iterations");

    const int ran = hostRan_[0];
    if ((batch - ran) * swapsPerIteration % 2 != 0)
    {
      fieldSet_ = 1 - fieldSet_;  // undo the swaps of the skipped iterations' updates
    }
    std::vector<IterationStats> stats;
    for (int i = 0; i < ran; i++)
    {
      stats.push_back(ToStats(hostRecords_[i], validCount_));
    }
    return stats;
  }

  void CudaBackend::ExpectDownloads(const DownloadSet& downloads)
  {
    downloads_ = downloads;
  }

  std::vector<float> CudaBackend::HostImage()
  {
    return hostImages_.Take(grid_.VoxelCount());
  }

  Image CudaBackend::DownloadImage(const float* device)
  {
    Image image;
    image.geometry = grid_;
    image.voxels = HostImage();
    cuda::DownloadStaged(image.voxels, device, grid_.VoxelCount(), stream_.Get());
    return image;
  }

  DisplacementField CudaBackend::DownloadField()
  {
    RequireLevel("DownloadField");
    DisplacementField field;
    field.geometry = grid_;
    for (int c = 0; c < 3; c++)
    {
      field.axis[c] = HostImage();
      cuda::DownloadStaged(field.axis[c], Field(c), grid_.VoxelCount(), stream_.Get());
    }
    return field;
  }

  Image CudaBackend::DownloadWarped()
  {
    RequireLevel("DownloadWarped");
    return DownloadImage(warped_.Get());
  }

  Image CudaBackend::DownloadCorrected()
  {
    RequireLevel("DownloadCorrected");
    return DownloadImage(hasCorrection_ ? corrected_.Get() : fixed_);
  }

  Image CudaBackend::DownloadA()
  {
    RequireLevel("DownloadA");
    return DownloadImage(a_.Get());
  }

  Image CudaBackend::DownloadB()
  {
    RequireLevel("DownloadB");
    return DownloadImage(b_.Get());
  }
}
