// disc-bench: times DISC and plain demons on the CUDA back end, DISC on the CPU back end
// (and ITK's symmetric-forces demons when built with ITK) on paper-size and full-resolution
// synthetic cases; prints a table and, with --json, writes the numbers to a file.
#include "BenchCase.h"
#include "BenchRuns.h"
#include "JsonWriter.h"
#include "KernelBandwidth.h"
#include "OutsideLevels.h"
#include "PipelineBench.h"

#include "Exception.h"
#include "NumberOption.h"
#include "Pyramid.h"
#include "backends/cuda/CudaBackend.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace
{
  using namespace disc;
  using namespace disc::bench;

  constexpr double kPublishedDiscSeconds = 69;    // the method's paper, 256x256x68
  constexpr double kPublishedDemonsSeconds = 20;

  struct Options
  {
    std::vector<std::array<int, 3>> sizes{{{256, 256, 68}}, {{512, 512, 136}}};
    int repeat = 3;
    size_t cpuMaxVoxels = 5000000;  // CPU DISC only on cases up to this size
    int threads = 0;
    int kernelRepetitions = 20;
    bool cuda = true;
    std::vector<int> itkIterations;  // per level, coarsest first; default: CUDA demons' counts
    std::string json;
    bool pipeline = false;  // the use case stage by stage instead of the engine benchmark
    PipelineOptions pipelineOptions;
  };

  std::array<int, 3> ParseSize(const std::string& text)
  {
    std::array<int, 3> size{{0, 0, 0}};
    if (std::sscanf(text.c_str(), "%dx%dx%d", &size[0], &size[1], &size[2]) != 3 ||
        size[0] <= 0 || size[1] <= 0 || size[2] <= 0)
    {
      throw Exception(ErrorKind::BadParameter, "bad size '" + text + "' (expected e.g. 256x256x68)");
    }
    return size;
  }

  Options ParseOptions(int argc, char** argv)
  {
    Options o;
    for (int i = 1; i < argc; i++)
    {
      const std::string arg = argv[i];
      auto value = [&]() -> std::string {
        if (i + 1 >= argc)
        {
          throw Exception(ErrorKind::BadParameter, arg + " needs a value");
        }
        return argv[++i];
      };
      if (arg == "--sizes")
      {
        o.sizes.clear();
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
        {
          o.sizes.push_back(ParseSize(item));
        }
      }
      else if (arg == "--repeat")
      {
        o.repeat = cli::ParseInt(arg, value(), 1);
      }
      else if (arg == "--cpu-max-voxels")
      {
        o.cpuMaxVoxels = static_cast<size_t>(cli::ParseInt(arg, value(), 0));
      }
      else if (arg == "--threads")
      {
        o.threads = cli::ParseInt(arg, value(), 0);
      }
      else if (arg == "--no-cuda")
      {
        o.cuda = false;
      }
      else if (arg == "--itk-iterations")
      {
        std::stringstream list(value());
        for (std::string item; std::getline(list, item, ',');)
        {
          o.itkIterations.push_back(cli::ParseInt(arg, item, 1));
        }
      }
      else if (arg == "--pipeline")
      {
        o.pipeline = true;
      }
      else if (arg == "--seeds")
      {
        o.pipelineOptions.seeds = cli::ParseInt(arg, value(), 1);
      }
      else if (arg == "--ct-size")
      {
        o.pipelineOptions.ctSize = ParseSize(value());
      }
      else if (arg == "--pipeline-deformable")
      {
        o.pipelineOptions.deformable = true;
      }
      else if (arg == "--json")
      {
        o.json = value();
      }
      else if (arg == "--help")
      {
        std::cout << "disc-bench [--sizes 256x256x68,512x512x136] [--repeat 3]\n"
                     "           [--cpu-max-voxels 5000000] [--threads N] [--json FILE]\n"
                     "           [--no-cuda] [--itk-iterations 300,11 (coarsest first)]\n"
                     "disc-bench --pipeline [--seeds 3] [--ct-size 512x512x80] [--pipeline-deformable]\n"
                     "           [--threads N] [--json FILE]\n";
        std::exit(0);
      }
      else
      {
        throw Exception(ErrorKind::BadParameter, "unknown argument " + arg);
      }
    }
    return o;
  }

  // The engine's time before the first level and after the last one, over all of it (NaN for
  // a run the engine did not time, such as ITK's).
  double OutsideLevelsShare(const RunSummary& run)
  {
    const double outside = run.beforeLevelsSeconds + run.afterLevelsSeconds;
    return outside > 0 ? outside / run.engineSeconds : NAN;
  }

  void PrintRun(const char* name, const RunSummary& run, double published)
  {
    std::printf("  %-22s %8.3f s", name, run.wallSeconds);
    if (published > 0)
    {
      std::printf("  (%7.1fx the published %.0f s)", published / run.wallSeconds, published);
    }
    std::printf("  field error vs truth %.3f mm\n", run.meanTruthErrorMm);
    std::printf("      before the levels (upload, mean match, median(a)): %.1f ms; after them "
                "(final warp, downloads): %.1f ms; outside the levels: %.1f%% of the engine's "
                "time (target at 512: <= 10%%)\n",
                1e3 * run.beforeLevelsSeconds, 1e3 * run.afterLevelsSeconds,
                100 * OutsideLevelsShare(run));
    for (const LevelSummary& level : run.levels)
    {
      std::printf("      level %d (%s): %3d iterations, %8.3f ms/iteration\n", level.level,
                  level.grid.c_str(), level.iterations, level.msPerIteration);
    }
  }

  void WriteRun(JsonWriter& json, const char* key, const RunSummary& run, double published)
  {
    json.BeginObject(key);
    json.String("backend", run.backend);
    json.String("mode", run.mode);
    json.Number("wallSeconds", run.wallSeconds);
    json.Number("engineSeconds", run.engineSeconds);
    json.Number("beforeLevelsSeconds", run.beforeLevelsSeconds);
    json.Number("afterLevelsSeconds", run.afterLevelsSeconds);
    json.Number("outsideLevelsShare", OutsideLevelsShare(run));
    json.Number("publishedSeconds", published);
    json.Number("speedupVsPublished", published > 0 ? published / run.wallSeconds : NAN);
    json.Number("meanTruthErrorMm", run.meanTruthErrorMm);
    json.BeginArray("levels");
    for (const LevelSummary& level : run.levels)
    {
      json.BeginObject();
      json.Number("level", level.level);
      json.String("grid", level.grid);
      json.Number("iterations", level.iterations);
      json.Number("msPerIteration", level.msPerIteration);
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
  }
}

int main(int argc, char** argv)
{
  try
  {
    Options options = ParseOptions(argc, argv);
    options.pipelineOptions.threads = options.threads;
    std::ofstream jsonFile;
    if (!options.json.empty())
    {
      jsonFile.open(options.json);
      if (!jsonFile)
      {
        throw Exception(ErrorKind::BadParameter, "cannot write " + options.json);
      }
    }
    JsonWriter json(jsonFile);
    json.BeginObject();
    if (options.pipeline)
    {
#if defined(DISC_BENCH_WITH_ITK)
      RunPipelineBench(options.pipelineOptions, json);
      json.EndObject();
      return 0;
#else
      throw Exception(ErrorKind::BadParameter, "--pipeline needs disc-bench built with ITK");
#endif
    }

    std::string reason = "none (--no-cuda)";
    if (options.cuda && !CudaDeviceUsable(reason))
    {
      throw Exception(ErrorKind::Device, "disc-bench needs a CUDA device (or --no-cuda): " + reason);
    }
    std::cout << "device: " << reason << "\n";
    json.String("device", reason);
    json.BeginArray("cases");

    for (const auto& size : options.sizes)
    {
      const BenchCase c = MakeBenchCase(size, options.threads);
      const size_t voxels = c.cbct.geometry.VoxelCount();
      const double published = size == std::array<int, 3>{{256, 256, 68}} ? 1 : 0;
      std::printf("\ncase %s (%zu voxels, %.1f MiB of CUDA device memory needed)\n",
                  c.name.c_str(), voxels, CudaDeviceBytesNeeded(c.cbct.geometry) / 1048576.0);

      json.BeginObject();
      json.String("case", c.name);
      json.Number("voxels", static_cast<double>(voxels));
      json.Number("deviceBytesNeeded", static_cast<double>(CudaDeviceBytesNeeded(c.cbct.geometry)));
      RunSummary cudaDisc, cudaDemons;
      if (options.cuda)
      {
        cudaDisc = RunRegistration(c, Mode::Disc, DeviceChoice::Cuda, options.repeat);
        const RunSummary cudaDiscNoGraphs =
          RunRegistration(c, Mode::Disc, DeviceChoice::Cuda, options.repeat, false);
        cudaDemons = RunRegistration(c, Mode::Demons, DeviceChoice::Cuda, options.repeat);
        // What the plugin's jobs download (Plugin/RegistrationJob.cpp): the field and the
        // corrected CBCT, not the warped CT or the a, b maps.
        DownloadSet pluginOutputs;
        pluginOutputs.warped = false;
        pluginOutputs.maps = false;
        const RunSummary cudaDiscPlugin =
          RunRegistration(c, Mode::Disc, DeviceChoice::Cuda, options.repeat, true, pluginOutputs);
        PrintRun("CUDA DISC", cudaDisc, published * kPublishedDiscSeconds);
        PrintRun("CUDA DISC, no graphs", cudaDiscNoGraphs, published * kPublishedDiscSeconds);
        PrintRun("CUDA DISC, the plugin's outputs (field, corrected CBCT)", cudaDiscPlugin,
                 published * kPublishedDiscSeconds);
        PrintRun("CUDA plain demons", cudaDemons, published * kPublishedDemonsSeconds);
        WriteRun(json, "cudaDisc", cudaDisc, published * kPublishedDiscSeconds);
        WriteRun(json, "cudaDiscWithoutGraphs", cudaDiscNoGraphs, published * kPublishedDiscSeconds);
        WriteRun(json, "cudaDiscPluginOutputs", cudaDiscPlugin, published * kPublishedDiscSeconds);
        WriteRun(json, "cudaDemons", cudaDemons, published * kPublishedDemonsSeconds);
      }

      if (voxels <= options.cpuMaxVoxels)
      {
        const RunSummary cpuDisc = RunRegistration(c, Mode::Disc, DeviceChoice::Cpu, 1);
        PrintRun("CPU DISC", cpuDisc, published * kPublishedDiscSeconds);
        WriteRun(json, "cpuDisc", cpuDisc, published * kPublishedDiscSeconds);
        if (options.cuda)
        {
          const FieldDifference d = CompareFields(cpuDisc.result.field, cudaDisc.result.field);
          std::printf("  CPU vs CUDA DISC field: max %.4g mm, mean %.4g mm; iterations cpu",
                      d.maxMm, d.meanMm);
          for (int it : cpuDisc.result.iterationsPerLevel) std::printf(" %d", it);
          std::printf(", cuda");
          for (int it : cudaDisc.result.iterationsPerLevel) std::printf(" %d", it);
          std::printf(" (index = level)\n");
          json.BeginObject("cpuVsCudaDiscField");
          json.Number("maxMm", d.maxMm);
          json.Number("meanMm", d.meanMm);
          json.EndObject();
        }
      }
      else
      {
        std::printf("  CPU DISC skipped (over --cpu-max-voxels)\n");
      }
#if defined(DISC_BENCH_WITH_ITK)
      RunSummary reference = cudaDemons;
      if (!options.itkIterations.empty())
      {
        reference.levels.clear();
        for (size_t l = 0; l < options.itkIterations.size(); l++)
        {
          LevelSummary level;
          level.level = static_cast<int>(options.itkIterations.size() - 1 - l);
          level.iterations = options.itkIterations[l];
          const Geometry grid = LevelGeometry(c.cbct.geometry, LevelShrink(level.level));
          level.grid = std::to_string(grid.size[0]) + "x" + std::to_string(grid.size[1]) + "x" +
                       std::to_string(grid.size[2]);
          reference.levels.push_back(level);
        }
      }
      if (!reference.levels.empty())
      {
        const RunSummary itk = RunItkSymmetricDemons(c, reference, RegistrationParams().smoothingSigma);
        PrintRun("ITK symmetric demons", itk, published * kPublishedDemonsSeconds);
        WriteRun(json, "itkSymmetricDemons", itk, published * kPublishedDemonsSeconds);
      }
#else
      std::printf("  ITK symmetric demons: not built (configure with ITK)\n");
#endif
      if (!options.cuda)
      {
        json.EndObject();
        continue;
      }

      const std::vector<StepTiming> steps = TimeOutsideLevels(c, options.repeat);
      std::printf("  outside the levels, CUDA back end step by step (median of %d, a fresh back "
                  "end each):\n",
                  options.repeat);
      json.BeginArray("outsideLevelSteps");
      for (const StepTiming& step : steps)
      {
        std::printf("      %-50s %8.2f ms\n", step.name.c_str(), step.ms);
        json.BeginObject();
        json.String("name", step.name);
        json.Number("ms", step.ms);
        json.EndObject();
      }
      json.EndArray();

      const BandwidthReport bw = MeasureKernels(c, options.kernelRepetitions);
      std::printf("  kernels on %s: datasheet peak %.0f GB/s, device copy %.0f GB/s\n",
                  bw.device.c_str(), bw.peakGBs, bw.copyGBs);
      for (const KernelTiming& k : bw.kernels)
      {
        std::printf("      %-26s %5.1f B/voxel %8.4f ms %7.0f GB/s (%3.0f%% of copy)\n",
                    k.name.c_str(), k.bytesPerVoxel, k.ms, k.gbPerSecond,
                    100 * k.gbPerSecond / bw.copyGBs);
      }
      const double fullLevelMs = cudaDisc.levels.empty() ? NAN : cudaDisc.levels.back().msPerIteration;
      std::printf("  DISC iteration at full resolution: %.1f B/voxel -> floor %.3f ms at copy "
                  "bandwidth; kernels %.3f ms; measured %.3f ms (%.2fx the floor, target 2x); "
                  "fill %.3f ms, %d passes over %.0f%% masked voxels\n",
                  bw.iterationBytesPerVoxel, bw.iterationFloorMs, bw.iterationKernelMs,
                  fullLevelMs, fullLevelMs / bw.iterationFloorMs, bw.fillMs, bw.fillPasses,
                  100 * bw.maskedFraction);
      json.BeginObject("kernels");
      json.String("device", bw.device);
      json.Number("peakGBs", bw.peakGBs);
      json.Number("copyGBs", bw.copyGBs);
      json.Number("fillPasses", bw.fillPasses);
      json.Number("maskedFraction", bw.maskedFraction);
      json.Number("iterationBytesPerVoxel", bw.iterationBytesPerVoxel);
      json.Number("iterationFloorMs", bw.iterationFloorMs);
      json.Number("iterationKernelMs", bw.iterationKernelMs);
      json.Number("iterationMeasuredMs", fullLevelMs);
      json.Number("iterationOverFloor", fullLevelMs / bw.iterationFloorMs);
      json.Number("fillMs", bw.fillMs);
      json.BeginArray("list");
      for (const KernelTiming& k : bw.kernels)
      {
        json.BeginObject();
        json.String("name", k.name);
        json.Number("bytesPerVoxel", k.bytesPerVoxel);
        json.Number("ms", k.ms);
        json.Number("GBs", k.gbPerSecond);
        json.EndObject();
      }
      json.EndArray();
      json.EndObject();
      json.EndObject();
    }
    json.EndArray();
    json.EndObject();
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-bench: " << e.what() << "\n";
    return 1;
  }
}
