#include "RigidRegistration.h"

#include "Exception.h"
#include "ImageStatistics.h"
#include "IndexBox.h"
#include "RigidSteps.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

namespace disc
{
  namespace rigid
  {
    namespace
    {
      constexpr double kSearchStep = 10.0;  // mm; the search covers +-20 mm on each axis

      itk::Point<double, 3> ToPoint(const Vec3& v)
      {
        itk::Point<double, 3> p;
        for (unsigned a = 0; a < 3; a++)
        {
          p[a] = v[a];
        }
        return p;
      }

      Vec3 Difference(const Vec3& a, const Vec3& b)
      {
        return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
      }

      // Points of the fixed image's mask (all of it without one), at most about kOverlapPoints.
      constexpr size_t kOverlapPoints = 20000;
      std::vector<Vec3> OverlapPoints(const Inputs& inputs)
      {
        const Geometry& g = inputs.fixedGrid;
        const size_t count = g.VoxelCount();
        const size_t stride = std::max<size_t>(1, count / kOverlapPoints);
        std::vector<Vec3> points;
        for (size_t v = 0; v < count; v += stride)
        {
          if (!inputs.mask || inputs.mask->voxels[v])
          {
            const size_t x = v % g.size[0], y = (v / g.size[0]) % g.size[1], z = v / (g.size[0] * g.size[1]);
            points.push_back(g.IndexToPoint({{double(x), double(y), double(z)}}));
          }
        }
        return points;
      }

      // The share of `points`, moved by `translation`, inside the moving image's grid.
      double OverlapShare(const std::vector<Vec3>& points, const Geometry& moving, const Vec3& translation)
      {
        size_t inside = 0;
        for (const Vec3& p : points)
        {
          inside += moving.ContainsIndex(
            moving.PointToIndex({{p[0] + translation[0], p[1] + translation[1], p[2] + translation[2]}}));
        }
        return points.empty() ? 0.0 : static_cast<double>(inside) / points.size();
      }
    }

    void PrepareInputs(const Image& fixed, const Mask* fixedMask, const Image& moving, Inputs& inputs)
    {
      // Only the mask's bounding box matters: cropping saves most of the later work.
      inputs.fixed = &fixed;
      inputs.fixedBox = fixedMask ? BoundingBox(*fixedMask) : WholeBox(fixed.geometry);
      inputs.fixedGrid = BoxGeometry(fixed.geometry, inputs.fixedBox);
      if (fixedMask)
      {
        inputs.croppedMask = Crop(*fixedMask, inputs.fixedBox);
        inputs.mask = &inputs.croppedMask;
      }
      inputs.moving = &moving;
      inputs.fixedWindow = IntensityQuantiles(fixed, inputs.fixedBox, inputs.mask, kLowQuantile, kHighQuantile);
      inputs.movingWindow =
        IntensityQuantiles(moving, WholeBox(moving.geometry), nullptr, kLowQuantile, kHighQuantile);
      inputs.rotationCentre =
        WeightedCentroid(fixed, inputs.fixedBox, inputs.mask, inputs.fixedWindow[0], inputs.fixedWindow[1]);
    }

    Vec3 ChooseStartTranslation(const Inputs& inputs, const StartMetric& metric,
                                const RunContext& context, std::string& initialization)
    {
      const Vec3& fixedCentroid = inputs.rotationCentre;
      const Vec3 movingCentroid = WeightedCentroid(*inputs.moving, WholeBox(inputs.moving->geometry), nullptr,
                                                   inputs.movingWindow[0], inputs.movingWindow[1]);
      struct Candidate
      {
        const char* name;
        Vec3 translation;
      };
      const Candidate candidates[] = {
        {"identity", {{0, 0, 0}}},
        {"centroids", Difference(movingCentroid, fixedCentroid)},
        {"centres", Difference(GridCentre(inputs.moving->geometry), GridCentre(inputs.fixedGrid))}};
      // Mutual information rises as the overlap shrinks (fewer, more uniform samples): a start
      // that slides the images half apart can beat the right one. Starts are compared by MI
      // weighted by the share of the fixed image they overlap, so a start gives up overlap only
      // for a proportionally better match.
      const std::vector<Vec3> points = OverlapPoints(inputs);
      double best = std::numeric_limits<double>::infinity();
      Vec3 bestTranslation{{0, 0, 0}};
      auto consider = [&](const char* name, const Vec3& translation) {
        // No overlap at all makes the metric undefined (NaN): no candidate then.
        const double product = metric(translation) * OverlapShare(points, inputs.moving->geometry, translation);
        const double value = std::isfinite(product) ? product : std::numeric_limits<double>::infinity();
        if (value < best)
        {
          best = value;
          bestTranslation = translation;
          initialization = name;
        }
        return value;
      };
      for (const auto& candidate : candidates)
      {
        const double value = consider(candidate.name, candidate.translation);
        std::ostringstream line;
        line << "rigid start " << candidate.name << ": translation " << candidate.translation[0] << ", "
             << candidate.translation[1] << ", " << candidate.translation[2] << " mm, MI x overlap " << value;
        context.Log(LogLevel::Info, line.str());
      }
      // Gradient descent has a capture range of a few voxels of the coarsest level; set-up errors
      // of a few centimetres are found by a search on a grid of translations around the best start.
      const Vec3 centre = bestTranslation;
      const std::string chosen = initialization;
      for (double dz : {-kSearchStep, 0.0, kSearchStep})
        for (double dy : {-kSearchStep, 0.0, kSearchStep})
          for (double dx : {-kSearchStep, 0.0, kSearchStep})
            for (double scale : {1.0, 2.0})
            {
              if (dx != 0 || dy != 0 || dz != 0)
              {
                consider(chosen.c_str(), {{centre[0] + scale * dx, centre[1] + scale * dy, centre[2] + scale * dz}});
              }
            }
      initialization = chosen;
      std::ostringstream line;
      line << "rigid start after the translation search: " << bestTranslation[0] << ", " << bestTranslation[1]
           << ", " << bestTranslation[2] << " mm, MI x overlap " << best;
      context.Log(LogLevel::Info, line.str());
      if (!(best < std::numeric_limits<double>::infinity()))
      {
        throw Exception(ErrorKind::BadInput,
                        "rigid registration: the CT and the CBCT do not overlap from any starting point");
      }
      return bestTranslation;
    }

    Transform::Pointer StartingTransform(const Vec3& centre, const Vec3& translation)
    {
      auto transform = Transform::New();
      transform->SetCenter(ToPoint(centre));
      Transform::OutputVectorType t;
      for (unsigned a = 0; a < 3; a++)
      {
        t[a] = translation[a];
      }
      transform->SetTranslation(t);
      return transform;
    }

    RigidTransform FromItkTransform(const Transform& transform)
    {
      RigidTransform out;
      for (unsigned r = 0; r < 3; r++)
      {
        for (unsigned c = 0; c < 3; c++)
        {
          out.matrix[r][c] = transform.GetMatrix()(r, c);
        }
        out.translation[r] = transform.GetOffset()[r];
      }
      return out;
    }

    void ReportProgress(const RunContext& context, const std::vector<double>& levelWeight, int level,
                        int iteration, int iterationCap)
    {
      double total = 0, done = 0;
      for (size_t l = 0; l < levelWeight.size(); l++)
      {
        total += levelWeight[l];
        done += static_cast<int>(l) < level ? levelWeight[l] : 0.0;
      }
      done += levelWeight[level] * std::min(1.0, static_cast<double>(iteration) / iterationCap);
      context.Report(Stage::Rigid, done / total, level, iteration);
    }
  }

  RigidResult RegisterRigid(const Image& fixed, const Mask* fixedMask, const Image& moving,
                            const RigidParams& params, const RunContext& context)
  {
    const auto start = std::chrono::steady_clock::now();
    rigid::Inputs inputs;
    rigid::PrepareInputs(fixed, fixedMask, moving, inputs);
    RigidResult result = params.pyramid ? rigid::RegisterOnPyramid(inputs, params, context)
                                        : rigid::RegisterFullResolution(inputs, params, context);
    if (context.IsCancelled())
    {
      throw Exception(ErrorKind::Cancelled, "cancelled during the rigid registration");
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::ostringstream line;
    line << "rigid: start " << result.initialization << ", translation " << result.transform.translation[0]
         << ", " << result.transform.translation[1] << ", " << result.transform.translation[2]
         << " mm, rotation " << result.transform.RotationAngleDegrees() << " deg, MI " << result.metricValue
         << ", " << result.seconds << " s";
    context.Log(LogLevel::Info, line.str());
    return result;
  }
}
