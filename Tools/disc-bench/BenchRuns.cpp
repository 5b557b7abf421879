#include "BenchRuns.h"

#include "Pyramid.h"
#include "backends/BackendFactory.h"
#include "backends/cuda/CudaBackend.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace disc
{
  namespace bench
  {
    namespace
    {
      double Median(std::vector<double> values)
      {
        if (values.empty())
        {
          return NAN;
        }
        std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
        return values[values.size() / 2];
      }

      std::string GridName(const Geometry& g)
      {
        return std::to_string(g.size[0]) + "x" + std::to_string(g.size[1]) + "x" +
               std::to_string(g.size[2]);
      }

      // Per level, its wall time over its iterations (the CUDA back end returns iterations in
      // batches, so the log's time stamps come in steps).
      std::vector<LevelSummary> Levels(const RegistrationResult& r, const Geometry& full)
      {
        std::vector<LevelSummary> levels;
        for (int level = static_cast<int>(r.iterationsPerLevel.size()) - 1; level >= 0; level--)
        {
          LevelSummary s;
          s.level = level;
          s.grid = GridName(LevelGeometry(full, LevelShrink(level)));
          s.iterations = r.iterationsPerLevel[level];
          s.msPerIteration = 1e3 * r.secondsPerLevel[level] / std::max(1, s.iterations);
          levels.push_back(s);
        }
        return levels;
      }

      double MeanTruthError(const DisplacementField& u, const BenchCase& c)
      {
        double sum = 0;
        size_t count = 0;
        for (size_t v = 0; v < c.valid.voxels.size(); v++)
        {
          if (c.valid.voxels[v])
          {
            double e2 = 0;
            for (int k = 0; k < 3; k++)
            {
              const double e = u.axis[k][v] - c.truth.axis[k][v];
              e2 += e * e;
            }
            sum += std::sqrt(e2);
            count++;
          }
        }
        return count ? sum / count : NAN;
      }
    }

    RunSummary RunRegistration(const BenchCase& c, Mode mode, DeviceChoice device, int repeat,
                               bool cudaGraphs, const DownloadSet& outputs)
    {
      RegistrationParams params;
      params.mode = mode;
      params.device = device;
      const RegistrationInputs inputs{&c.cbct, &c.ct, &c.valid, outputs};
      RunSummary summary;
      summary.mode = ToString(mode);
      std::vector<double> walls;
      const int runs = device == DeviceChoice::Cpu ? repeat : repeat + 1;
      for (int r = 0; r < runs; r++)
      {
        auto backend = device == DeviceChoice::Cuda && !cudaGraphs
                         ? CreateCudaBackend(LogSink(), false)
                         : CreateBackend(device, LogSink());
        DeformableRegistration registration(params, *backend);
        const auto start = std::chrono::steady_clock::now();
        summary.result = registration.Run(inputs, RunContext());
        const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (runs == repeat || r > 0)
        {
          walls.push_back(wall);
        }
      }
      summary.backend = summary.result.backend;
      summary.wallSeconds = Median(walls);
      summary.engineSeconds = summary.result.seconds;
      summary.beforeLevelsSeconds = summary.result.secondsBeforeLevels;
      summary.afterLevelsSeconds = summary.result.seconds - summary.result.secondsBeforeLevels;
      for (double seconds : summary.result.secondsPerLevel)
      {
        summary.afterLevelsSeconds -= seconds;
      }
      summary.meanTruthErrorMm = MeanTruthError(summary.result.field, c);
      summary.levels = Levels(summary.result, c.cbct.geometry);
      return summary;
    }

    FieldDifference CompareFields(const DisplacementField& a, const DisplacementField& b)
    {
      FieldDifference d;
      const size_t n = a.axis[0].size();
      for (size_t v = 0; v < n; v++)
      {
        double e2 = 0;
        for (int k = 0; k < 3; k++)
        {
          const double e = a.axis[k][v] - b.axis[k][v];
          e2 += e * e;
        }
        d.maxMm = std::max(d.maxMm, std::sqrt(e2));
        d.meanMm += std::sqrt(e2);
      }
      d.meanMm /= static_cast<double>(n);
      return d;
    }
  }
}
