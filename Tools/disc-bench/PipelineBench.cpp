#include "PipelineBench.h"

#include "FieldOfView.h"
#include "RegisterCase.h"
#include "RigidFit.h"
#include "SyntheticCase.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace disc
{
  namespace bench
  {
    namespace
    {
      constexpr int kStride = 2;  // every second CBCT voxel along each axis is scored

      // The grid resized to `size` over the same extent and centre.
      Geometry Resized(Geometry grid, const std::array<int, 3>& size)
      {
        for (int a = 0; a < 3; a++)
        {
          const double centre = grid.origin[a] + 0.5 * (grid.size[a] - 1) * grid.spacing[a];
          grid.spacing[a] *= static_cast<double>(grid.size[a]) / size[a];
          grid.size[a] = size[a];
          grid.origin[a] = centre - 0.5 * (size[a] - 1) * grid.spacing[a];
        }
        return grid;
      }

      double Distance(const Vec3& p, const Vec3& q)
      {
        return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                         (p[2] - q[2]) * (p[2] - q[2]));
      }

      // The CBCT field-of-view points (every kStride-th voxel) and where the truth maps them.
      struct TruthPoints
      {
        std::vector<Vec3> cbct, ct;
      };

      TruthPoints SampleTruth(const SyntheticCase& c)
      {
        TruthPoints points;
        const Geometry& g = c.cbct.geometry;
        for (int k = 0; k < g.size[2]; k += kStride)
          for (int j = 0; j < g.size[1]; j += kStride)
            for (int i = 0; i < g.size[0]; i += kStride)
            {
              const size_t n = g.Index(i, j, k);
              if (c.cbctFov.voxels[n])
              {
                const Vec3 x = g.IndexToPoint({{double(i), double(j), double(k)}});
                const Vec3 u = g.AxesToLps({{c.truth.axis[0][n], c.truth.axis[1][n], c.truth.axis[2][n]}});
                points.cbct.push_back(x);
                points.ct.push_back({{x[0] + u[0], x[1] + u[1], x[2] + u[2]}});
              }
            }
        return points;
      }

      struct RigidScore
      {
        double meanToBestMm = 0;  // |found(x) - best rigid fit(x)| over the field of view
        double maxToBestMm = 0;
        double meanToTruthMm = 0;  // |found(x) - (x + truth(x))|
      };

      RigidScore Score(const TruthPoints& points, const RigidTransform& best, const RigidTransform& found)
      {
        RigidScore s;
        for (size_t n = 0; n < points.cbct.size(); n++)
        {
          const Vec3 y = found.Apply(points.cbct[n]);
          const double d = Distance(y, best.Apply(points.cbct[n]));
          s.meanToBestMm += d;
          s.maxToBestMm = std::max(s.maxToBestMm, d);
          s.meanToTruthMm += Distance(y, points.ct[n]);
        }
        const double count = std::max<double>(1, points.cbct.size());
        s.meanToBestMm /= count;
        s.meanToTruthMm /= count;
        return s;
      }

      double ProcessCpuSeconds()
      {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
      }

      // The one-minute load average: the machine may be shared, and wall times with it.
      double LoadAverage()
      {
        std::ifstream file("/proc/loadavg");
        double load = NAN;
        file >> load;
        return load;
      }

      void RunRigid(JsonWriter& json, const char* name, const SyntheticCase& c, const Mask& metricMask,
                    bool pyramid, const TruthPoints& points, const RigidTransform& best)
      {
        RigidParams params;
        params.pyramid = pyramid;
        const double load = LoadAverage();
        const double cpu = ProcessCpuSeconds();
        const auto start = std::chrono::steady_clock::now();
        const RigidResult r = RegisterRigid(c.cbct, &metricMask, c.ct, params, RunContext());
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double cpuSeconds = ProcessCpuSeconds() - cpu;
        const RigidScore s = Score(points, best, r.transform);
        std::string iterations;
        for (int it : r.iterationsPerLevel)
        {
          iterations += (iterations.empty() ? "" : "+") + std::to_string(it);
        }
        std::printf("  %-22s %7.3f s wall, %7.3f s CPU (load %.1f), %s iterations; vs the best rigid fit: "
                    "mean %.3f mm, max %.3f mm; vs the truth: mean %.3f mm\n",
                    name, wall, cpuSeconds, load, iterations.c_str(), s.meanToBestMm, s.maxToBestMm,
                    s.meanToTruthMm);
        json.BeginObject(name);
        json.Number("wallSeconds", wall);
        json.Number("cpuSeconds", cpuSeconds);
        json.Number("loadAverage", load);
        json.String("iterationsPerLevel", iterations);
        json.Number("meanToBestFitMm", s.meanToBestMm);
        json.Number("maxToBestFitMm", s.maxToBestMm);
        json.Number("meanToTruthMm", s.meanToTruthMm);
        json.EndObject();
      }

      // The whole use case on the CPU, each stage's seconds (the deformable stage per level).
      void RunCase(JsonWriter& json, const SyntheticCase& c)
      {
        CaseInput input;
        input.ct = &c.ct;
        input.cbct = &c.cbct;
        input.params.device = DeviceChoice::Cpu;
        const double load = LoadAverage();
        const CaseResult r = RegisterCase(input, RunContext());
        std::printf("  pipeline (load %.1f):", load);
        json.BeginObject("pipeline");
        json.Number("loadAverage", load);
        json.BeginObject("stageSeconds");
        for (const auto& [stage, seconds] : r.seconds.entries)
        {
          std::printf(" %s %.3f s", ToString(stage), seconds);
          json.Number(ToString(stage), seconds);
        }
        json.EndObject();
        std::printf("; total %.3f s; deformable levels:", r.totalSeconds);
        json.Number("totalSeconds", r.totalSeconds);
        json.BeginArray("deformableLevels");
        for (size_t l = r.registration.secondsPerLevel.size(); l-- > 0;)
        {
          std::printf(" %zu (%d iterations) %.3f s", l, r.registration.iterationsPerLevel[l],
                      r.registration.secondsPerLevel[l]);
          json.BeginObject();
          json.Number("level", static_cast<double>(l));
          json.Number("iterations", r.registration.iterationsPerLevel[l]);
          json.Number("seconds", r.registration.secondsPerLevel[l]);
          json.EndObject();
        }
        json.EndArray();
        json.EndObject();
        std::printf("\n");
      }
    }

    void RunPipelineBench(const PipelineOptions& options, JsonWriter& json)
    {
      json.BeginArray("pipeline");
      for (int seed = 1; seed <= options.seeds; seed++)
      {
        CaseOptions caseOptions = PaperCaseOptions();
        caseOptions.ctGrid = Resized(caseOptions.ctGrid, options.ctSize);
        caseOptions.seed = static_cast<uint64_t>(seed);
        caseOptions.threads = options.threads;
        const SyntheticCase c = MakeSyntheticCase(caseOptions);
        const TruthPoints points = SampleTruth(c);
        const RigidTransform best = BestRigidFit(points.cbct, points.ct);
        const Mask metricMask = RigidMetricMask(EstimateCbctFieldOfView(c.cbct, NAN));
        std::printf("\nseed %d: CBCT %dx%dx%d, CT %dx%dx%d; the best rigid fit to the truth is %.3f mm from "
                    "it on average\n",
                    seed, c.cbct.geometry.size[0], c.cbct.geometry.size[1], c.cbct.geometry.size[2],
                    c.ct.geometry.size[0], c.ct.geometry.size[1], c.ct.geometry.size[2],
                    Score(points, best, best).meanToTruthMm);
        json.BeginObject();
        json.Number("seed", seed);
        RunRigid(json, "rigidPyramid", c, metricMask, true, points, best);
        RunRigid(json, "rigidFullResolution", c, metricMask, false, points, best);
        if (options.deformable)
        {
          RunCase(json, c);
        }
        json.EndObject();
      }
      json.EndArray();
    }
  }
}
