#include "KernelBandwidth.h"

#include "GaussianKernel.h"
#include "Params.h"
#include "backends/cuda/DeviceBuffer.h"
#include "backends/cuda/Launchers.cuh"
#include "backends/cuda/PinnedBuffer.h"

#include <algorithm>
#include <functional>

namespace disc
{
  namespace bench
  {
    namespace
    {
      class EventTimer
      {
      public:
        EventTimer()
        {
          CheckCuda(cudaEventCreate(&start_), "cudaEventCreate");
          CheckCuda(cudaEventCreate(&stop_), "cudaEventCreate");
        }

        ~EventTimer()
        {
          cudaEventDestroy(start_);
          cudaEventDestroy(stop_);
        }

        // Median milliseconds of `body` over `repetitions` runs; `prepare` runs untimed first.
        double Median(cudaStream_t s, int repetitions, const std::function<void()>& body,
                      const std::function<void()>& prepare = {})
        {
          std::vector<double> times;
          for (int r = 0; r < repetitions + 1; r++)  // the first run warms up
          {
            if (prepare)
            {
              prepare();
            }
            CheckCuda(cudaEventRecord(start_, s), "cudaEventRecord");
            body();
            CheckCuda(cudaEventRecord(stop_, s), "cudaEventRecord");
            CheckCuda(cudaEventSynchronize(stop_), "kernel timing");
            float ms = 0;
            CheckCuda(cudaEventElapsedTime(&ms, start_, stop_), "cudaEventElapsedTime");
            if (r > 0)
            {
              times.push_back(ms);
            }
          }
          std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
          return times[times.size() / 2];
        }

      private:
        cudaEvent_t start_ = nullptr;
        cudaEvent_t stop_ = nullptr;
      };
    }

    BandwidthReport MeasureKernels(const BenchCase& c, int repetitions)
    {
      BandwidthReport report;
      int device = 0, clockKHz = 0, busBits = 0;
      CheckCuda(cudaGetDevice(&device), "cudaGetDevice");
      cudaDeviceProp properties{};
      CheckCuda(cudaGetDeviceProperties(&properties, device), "cudaGetDeviceProperties");
      CheckCuda(cudaDeviceGetAttribute(&clockKHz, cudaDevAttrMemoryClockRate, device), "attribute");
      CheckCuda(cudaDeviceGetAttribute(&busBits, cudaDevAttrGlobalMemoryBusWidth, device), "attribute");
      report.device = properties.name;
      report.peakGBs = 2.0 * clockKHz * 1e3 * (busBits / 8.0) / 1e9;

      const Geometry& g = c.cbct.geometry;
      const size_t n = g.VoxelCount();
      const cuda::Extent e{g.size[0], g.size[1], g.size[2]};
      CudaStream stream;
      cudaStream_t s = stream.Get();
      DeviceBuffer<float> fixed(n), moving(n), warped(n), corrected(n), a(n), b(n), spare(n);
      DeviceBuffer<uint8_t> valid(n);
      DeviceBuffer<uint16_t> state(n);
      const size_t maskWords = cuda::FillMaskWords(e);
      DeviceBuffer<uint32_t> fillMasks(3 * maskWords), frontier(n);
      const cuda::FillScratch scratch{{fillMasks.Get(), fillMasks.Get() + maskWords},
                                      fillMasks.Get() + 2 * maskWords, frontier.Get()};
      std::array<DeviceBuffer<float>, 3> field, other;
      DeviceBuffer<double> sums(4);
      DeviceBuffer<cuda::FillProgress> progress(1);
      fixed.Upload(c.cbct.voxels.data(), n, s);
      moving.Upload(c.ct.voxels.data(), n, s);
      valid.Upload(c.valid.voxels.data(), n, s);
      for (int k = 0; k < 3; k++)
      {
        field[k].Allocate(n);
        field[k].Upload(c.truth.axis[k].data(), n, s);  // a realistic field to warp with
        other[k].Allocate(n);
      }
      const float* fieldIn[3] = {field[0].Get(), field[1].Get(), field[2].Get()};
      const cuda::FieldPair pair{{field[0].Get(), field[1].Get(), field[2].Get()},
                                 {other[0].Get(), other[1].Get(), other[2].Get()}};
      const std::array<float, 3> spacing{{float(g.spacing[0]), float(g.spacing[1]),
                                          float(g.spacing[2])}};
      const std::array<float, 3> inverse{{1 / spacing[0], 1 / spacing[1], 1 / spacing[2]}};
      const RegistrationParams defaults;
      const std::vector<float> gaussian = GaussianKernel(defaults.smoothingSigma);
      DeviceBuffer<float> weights(gaussian.size());
      weights.Upload(gaussian.data(), gaussian.size(), s);
      const int taps = static_cast<int>(gaussian.size());
      const cuda::FillLaunch fillLaunch = cuda::PrepareFill(defaults.fillRadius);

      EventTimer timer;
      auto add = [&](const char* name, double bytesPerVoxel, double ms) {
        KernelTiming t;
        t.name = name;
        t.bytesPerVoxel = bytesPerVoxel;
        t.ms = ms;
        t.gbPerSecond = bytesPerVoxel * n / (ms * 1e-3) / 1e9;
        report.kernels.push_back(t);
      };
      auto coefficients = [&]() {
        progress.Zero(1, s);
        cuda::LaunchCoefficients(fixed.Get(), warped.Get(), valid.Get(), e, defaults.patchRadius,
                                 160.0f, 0.5f, 1.5f, a.Get(), b.Get(), state.Get(),
                                 progress.Get(), nullptr, s);
      };
      auto fill = [&]() {
        cuda::LaunchFill(fillLaunch, fixed.Get(), e, 1e-4f, a.Get(), b.Get(), state.Get(),
                         progress.Get(), scratch, nullptr, s);
      };

      // Read 4 B and write 4 B per voxel: the practical ceiling.
      report.copyGBs = 8.0 * n / (timer.Median(s, repetitions, [&]() {
        CheckCuda(cudaMemcpyAsync(spare.Get(), fixed.Get(), n * 4, cudaMemcpyDeviceToDevice, s),
                  "copy");
      }) * 1e-3) / 1e9;
      // u (12) + M (4, each voxel fetched about once) read, W (4) written.
      add("warp", 20, timer.Median(s, repetitions, [&]() {
        cuda::LaunchWarp(moving.Get(), fieldIn, e, inverse, warped.Get(), nullptr, s);
      }));
      // W, S (8) and valid (1) read; a, b (8) and the fill state (2) written.
      add("coefficients+mask", 19, timer.Median(s, repetitions, coefficients));
      // The fill state (2) read once; per pass the known and unknown bit masks read and
      // written (4 x 1/8); masked voxels' neighbourhoods come on top.
      const double fillMs = timer.Median(s, repetitions, fill, coefficients);
      report.fillMs = fillMs;
      cuda::FillProgress counts{};
      progress.Download(&counts, 1, s);
      stream.Synchronize("fill counters");
      report.fillPasses = counts.passes;
      report.maskedFraction = static_cast<double>(counts.masked) / static_cast<double>(n);
      add("fill (all passes)", 2.0 + 0.5 * report.fillPasses, fillMs);
      // S, a, b (12) and valid (1) read; S' (4) written.
      add("apply a S + b", 17, timer.Median(s, repetitions, [&]() {
        cuda::LaunchApplyCorrection(fixed.Get(), a.Get(), b.Get(), valid.Get(), n,
                                    corrected.Get(), sums.Get(), nullptr, s);
      }));
      // S', W (8), valid (1) and u (12) read; u (12) written to the other slot set.
      add("demons update", 33, timer.Median(s, repetitions, [&]() {
        cuda::LaunchDemonsUpdate(corrected.Get(), warped.Get(), valid.Get(), e, spacing,
                                 1.0f, 0, 1.0f, pair, sums.Get(), nullptr, s);
      }));
      const char* axes[3] = {"gaussian x (3 components)", "gaussian y (3 components)",
                             "gaussian z (3 components)"};
      for (int axis = 0; axis < 3; axis++)
      {
        add(axes[axis], 24, timer.Median(s, repetitions, [&]() {
          cuda::LaunchConvolve(pair, e, axis, weights.Get(), taps, nullptr, s);
        }));
      }
      stream.Synchronize("kernel timing");

      // One DISC iteration = warp, coefficients, fill, apply, update, three Gaussian axes.
      for (const KernelTiming& t : report.kernels)
      {
        report.iterationBytesPerVoxel += t.bytesPerVoxel;
        report.iterationKernelMs += t.ms;
      }
      report.iterationFloorMs = report.iterationBytesPerVoxel * n / (report.copyGBs * 1e9) * 1e3;
      return report;
    }
  }
}
