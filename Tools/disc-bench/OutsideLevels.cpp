#include "OutsideLevels.h"

#include "Log.h"
#include "Params.h"
#include "backends/cuda/CudaBackend.h"
#include "backends/cuda/CudaCheck.h"
#include "backends/cuda/DeviceBuffer.h"
#include "backends/cuda/PinnedBuffer.h"
#include "backends/cuda/StagedCopy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <thread>

namespace disc
{
  namespace bench
  {
    namespace
    {
      using Clock = std::chrono::steady_clock;

      volatile float sink = 0;  // keeps the timed host allocations from being optimised away

      double MsSince(Clock::time_point start)
      {
        return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      }

      double Median(std::vector<double> values)
      {
        std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
        return values[values.size() / 2];
      }

      // The driver's steps around the levels, in its order, each timed alone.
      std::vector<double> OneRun(const BenchCase& c, std::vector<std::string>& names)
      {
        const Geometry& g = c.cbct.geometry;
        auto backend = CreateCudaBackend(LogSink());
        std::vector<double> ms;
        names.clear();
        auto step = [&](const char* name, const std::function<void()>& body) {
          const Clock::time_point start = Clock::now();
          body();
          ms.push_back(MsSince(start));
          names.push_back(name);
        };
        step("SetInputs (upload of CBCT, CT, mask)", [&]() {
          backend->SetInputs(c.cbct, c.ct, c.valid);
        });
        step("ValidMeans + ShiftFixed", [&]() {
          const auto means = backend->ValidMeans();
          backend->ShiftFixed(static_cast<float>(means[1] - means[0]));
        });
        step("MedianPatchRatio", [&]() {
          backend->MedianPatchRatio(RegistrationParams().patchRadius);
        });
        step("BeginLevel (full resolution, inside the levels)", [&]() {
          backend->BeginLevel(g, 1);
        });
        step("32 DISC iterations (inside the levels)", [&]() {
          IterationSettings settings;
          settings.correct = true;
          backend->RunIterations(settings, 32, std::vector<double>(settings.stopWindow, NAN));
        });
        // A registration's levels last longer than that: the host memory the back end
        // prepares for the downloads meanwhile is ready when they start.
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        step("final WarpMoving", [&]() {
          backend->WarpMoving();
          backend->ReadStats();  // waits for the warp
        });
        step("DownloadField", [&]() { backend->DownloadField(); });
        step("DownloadWarped", [&]() { backend->DownloadWarped(); });
        step("DownloadCorrected", [&]() { backend->DownloadCorrected(); });
        step("DownloadA", [&]() { backend->DownloadA(); });
        step("DownloadB", [&]() { backend->DownloadB(); });

        // One image to the host, by parts.
        const size_t n = g.VoxelCount();
        DeviceBuffer<float> device(n);
        CudaStream stream;
        device.Zero(n, stream.Get());
        stream.Synchronize("bench buffer");
        step("one image: zero-filled host vector only", [&]() {
          Image image(g);
          sink = image.voxels[n / 2];
        });
        step("one image: vector + pageable cudaMemcpy", [&]() {
          Image image(g);
          CheckCuda(cudaMemcpy(image.voxels.data(), device.Get(), n * sizeof(float),
                               cudaMemcpyDeviceToHost),
                    "pageable download");
          sink = image.voxels[n / 2];
        });
        step("one image: staged copy appended to a reserved vector", [&]() {
          Image image;
          cuda::DownloadStaged(image.voxels, device.Get(), n, stream.Get());
          sink = image.voxels[n / 2];
        });
        // The back end's path: the vector was touched while the levels ran.
        std::vector<float> touched(n);
        step("one image: staged copy into a touched vector", [&]() {
          cuda::DownloadStaged(touched, device.Get(), n, stream.Get());
        });
        // Pinning the touched vector in place instead, so the DMA writes it directly.
        step("one image: cudaHostRegister of a touched vector", [&]() {
          CheckCuda(cudaHostRegister(touched.data(), n * sizeof(float), cudaHostRegisterDefault),
                    "cudaHostRegister");
        });
        step("one image: DMA into the registered vector", [&]() {
          CheckCuda(cudaMemcpy(touched.data(), device.Get(), n * sizeof(float), cudaMemcpyDeviceToHost),
                    "registered download");
        });
        step("one image: cudaHostUnregister", [&]() {
          CheckCuda(cudaHostUnregister(touched.data()), "cudaHostUnregister");
        });
        PinnedBuffer<float> pinned(n);
        step("one image: DMA into page-locked memory only", [&]() {
          CheckCuda(cudaMemcpy(pinned.Get(), device.Get(), n * sizeof(float),
                               cudaMemcpyDeviceToHost),
                    "pinned download");
        });
        return ms;
      }
    }

    std::vector<StepTiming> TimeOutsideLevels(const BenchCase& c, int repeat)
    {
      std::vector<std::string> names;
      std::vector<std::vector<double>> runs;
      for (int r = 0; r < repeat + 1; r++)  // the first run warms up
      {
        std::vector<double> ms = OneRun(c, names);
        if (r > 0)
        {
          runs.push_back(ms);
        }
      }
      std::vector<StepTiming> steps(names.size());
      for (size_t s = 0; s < names.size(); s++)
      {
        std::vector<double> values;
        for (const auto& run : runs)
        {
          values.push_back(run[s]);
        }
        steps[s].name = names[s];
        steps[s].ms = Median(values);
      }
      return steps;
    }
  }
}
