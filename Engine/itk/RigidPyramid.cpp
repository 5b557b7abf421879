// The default rigid stage: a coarse-to-fine descent on block-averaged copies of both images
// (the CT is brought to about the level's spacing before anything is sampled), a fixed sample
// budget per level and a regular-step descent that halves its step when it overshoots.
#include "Exception.h"
#include "InPlaneBlocks.h"
#include "RigidSteps.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>

namespace disc
{
  namespace rigid
  {
    namespace
    {
      using Samples = Metric::FixedSampledPointSetType;
      using Parameters = Transform::ParametersType;

      constexpr double kInitialStepShare = 0.5;    // of the level's spacing
      constexpr double kMinimumStepShare = 0.002;  // the level has converged below this step
      constexpr double kGrowth = 1.5;              // of the step after a success that kept its direction
      constexpr double kMaskedShare = 0.5;         // a block is in the mask if this share of it is

      // The level's copy of the images and the fixed samples.
      struct Level
      {
        double spacingMm = 0;
        ItkImage::Pointer fixed;
        ItkImage::Pointer moving;
        Samples::Pointer samples;
        double sampleRadius = 0;  // RMS distance of the samples from the rotation centre, mm
      };

      using Blocks = std::array<int, 3>;

      Blocks BlockFactors(const Geometry& geometry, double targetMm)
      {
        Blocks f{};
        for (int a = 0; a < 3; a++)
        {
          f[a] = std::max(1, static_cast<int>(std::lround(targetMm / geometry.spacing[a])));
          f[a] = std::min(f[a], geometry.size[a]);
        }
        return f;
      }

      // store(coarse index, sum over its block of voxel(v)) for every coarse voxel, coarse slices
      // in parallel, where the fine row j, k is voxel(rowStart(j, k)), voxel(rowStart(j, k) + 1),
      // ... The fine rows are read once each, in memory order (a block at a time read f[1] x f[2]
      // strided rows per coarse voxel: most of the stage's set-up); each block still sums in the
      // order k, j, i.
      template <typename RowStart, typename Voxel, typename Store>
      void ForEachBlock(const Geometry& coarse, const Blocks& f, const RowStart& rowStart, const Voxel& voxel,
                        const Store& store)
      {
        const int width = coarse.size[0];
#pragma omp parallel for schedule(static)
        for (int ck = 0; ck < coarse.size[2]; ck++)
        {
          std::vector<double> sums(static_cast<size_t>(width));
          for (int cj = 0; cj < coarse.size[1]; cj++)
          {
            std::fill(sums.begin(), sums.end(), 0.0);
            for (int k = ck * f[2]; k < (ck + 1) * f[2]; k++)
            {
              for (int j = cj * f[1]; j < (cj + 1) * f[1]; j++)
              {
                size_t v = rowStart(j, k);
                for (int ci = 0; ci < width; ci++)
                {
                  double sum = sums[ci];
                  for (int i = 0; i < f[0]; i++)
                  {
                    sum += voxel(v++);
                  }
                  sums[ci] = sum;
                }
              }
            }
            for (int ci = 0; ci < width; ci++)
            {
              store(coarse.Index(ci, cj, ck), sums[ci]);
            }
          }
        }
      }

      // Block means of the image's part in `box` clamped to `window`, written straight into the
      // ITK image the metric reads.
      ItkImage::Pointer BlockMeans(const Image& image, const IndexBox& box, const Blocks& f, const Window& window)
      {
        const Geometry coarse = BlockGeometry(BoxGeometry(image.geometry, box), f);
        ItkImage::Pointer means = NewItkImage(coarse);
        float* out = means->GetBufferPointer();
        const double inverse = 1.0 / (f[0] * f[1] * f[2]);
        ForEachBlock(
          coarse, f,
          [&](int j, int k) { return image.geometry.Index(box.first[0], j + box.first[1], k + box.first[2]); },
          [&](size_t v) { return static_cast<double>(std::clamp(image.voxels[v], window[0], window[1])); },
          [&](size_t c, double sum) { out[c] = static_cast<float>(sum * inverse); });
        return means;
      }

      // The coarse voxels whose block lies mostly inside the mask (all of them without one).
      std::vector<size_t> MaskedVoxels(const Mask* mask, const Geometry& fine, const Geometry& coarse,
                                       const Blocks& f)
      {
        std::vector<size_t> voxels;
        if (!mask)
        {
          voxels.resize(coarse.VoxelCount());
          std::iota(voxels.begin(), voxels.end(), size_t{0});
          return voxels;
        }
        std::vector<uint8_t> inside(coarse.VoxelCount(), 0);
        const double needed = kMaskedShare * f[0] * f[1] * f[2];
        ForEachBlock(
          coarse, f, [&](int j, int k) { return fine.Index(0, j, k); },
          [&](size_t v) { return mask->voxels[v] ? 1.0 : 0.0; },
          [&](size_t c, double sum) { inside[c] = sum >= needed ? 1 : 0; });
        for (size_t c = 0; c < inside.size(); c++)
        {
          if (inside[c])
          {
            voxels.push_back(c);
          }
        }
        return voxels;
      }

      // At most `budget` of the masked voxels, drawn without repetition, each moved by a random
      // offset within its voxel (so the samples do not line up with either grid).
      Samples::Pointer DrawSamples(std::vector<size_t> voxels, const Geometry& grid, int budget,
                                   const Vec3& centre, std::mt19937& random, double& radius)
      {
        const size_t count = std::min(voxels.size(), static_cast<size_t>(budget));
        for (size_t n = 0; n < count; n++)
        {
          std::uniform_int_distribution<size_t> pick(n, voxels.size() - 1);
          std::swap(voxels[n], voxels[pick(random)]);
        }
        std::uniform_real_distribution<double> jitter(-0.5, 0.5);
        auto samples = Samples::New();
        samples->Initialize();
        double sumSquares = 0;
        const size_t perSlice = static_cast<size_t>(grid.size[0]) * grid.size[1];
        for (size_t n = 0; n < count; n++)
        {
          const size_t v = voxels[n];
          const Vec3 index{{static_cast<double>(v % grid.size[0]) + jitter(random),
                            static_cast<double>((v / grid.size[0]) % grid.size[1]) + jitter(random),
                            static_cast<double>(v / perSlice) + jitter(random)}};
          const Vec3 p = grid.IndexToPoint(index);
          Samples::PointType point;
          for (unsigned a = 0; a < 3; a++)
          {
            point[a] = p[a];
            sumSquares += (p[a] - centre[a]) * (p[a] - centre[a]);
          }
          samples->SetPoint(static_cast<Samples::PointIdentifier>(n), point);
        }
        radius = count > 0 ? std::sqrt(sumSquares / count) : 0.0;
        return samples;
      }

      std::vector<Level> MakeLevels(const Inputs& inputs, const RigidParams& params, const Vec3& centre)
      {
        std::mt19937 random(kSamplingSeed);
        std::vector<Level> levels(params.levels);
        for (int l = 0; l < params.levels; l++)
        {
          Level& level = levels[l];
          level.spacingMm = params.finestSpacingMm * std::pow(2.0, params.levels - 1 - l);
          const Blocks fixedBlocks = BlockFactors(inputs.fixedGrid, level.spacingMm);
          const Geometry fixedGrid = BlockGeometry(inputs.fixedGrid, fixedBlocks);
          level.fixed = BlockMeans(*inputs.fixed, inputs.fixedBox, fixedBlocks, inputs.fixedWindow);
          level.moving = BlockMeans(*inputs.moving, WholeBox(inputs.moving->geometry),
                                    BlockFactors(inputs.moving->geometry, level.spacingMm), inputs.movingWindow);
          level.samples = DrawSamples(MaskedVoxels(inputs.mask, inputs.fixedGrid, fixedGrid, fixedBlocks),
                                      fixedGrid, params.samplesPerLevel, centre, random, level.sampleRadius);
        }
        return levels;
      }

      Metric::Pointer MakeMetric(const Level& level, const Transform::Pointer& transform, int bins)
      {
        auto metric = Metric::New();
        metric->SetNumberOfHistogramBins(bins);
        metric->SetUseMovingImageGradientFilter(false);
        metric->SetUseFixedImageGradientFilter(false);
        metric->SetFixedImage(level.fixed);
        metric->SetMovingImage(level.moving);
        metric->SetMovingTransform(transform);
        metric->SetFixedSampledPointSet(level.samples);
        metric->SetUseSampledPointSet(true);
        metric->Initialize();
        return metric;
      }

      // The metric's value and descent direction at the transform's parameters; +inf where it
      // cannot be evaluated.
      double Evaluate(const Metric::Pointer& metric, Metric::DerivativeType* derivative)
      {
        try
        {
          if (derivative)
          {
            double value = 0;
            metric->GetValueAndDerivative(value, *derivative);
            return value;
          }
          return metric->GetValue();
        }
        catch (const itk::ExceptionObject&)
        {
          return std::numeric_limits<double>::infinity();
        }
      }

      // The step along `descent` (versor part first, then translation, as the transform's
      // parameters) preconditioned so that each parameter moves the samples about as far per
      // unit, then scaled so that the samples move by about `stepMm`.
      Metric::DerivativeType ScaledStep(const Metric::DerivativeType& descent, double radius, double stepMm)
      {
        Metric::DerivativeType step(descent.Size());
        double rotation = 0, translation = 0;
        for (unsigned p = 0; p < 3; p++)
        {
          step[p] = descent[p] / (radius * radius);
          step[p + 3] = descent[p + 3];
          rotation += step[p] * step[p];
          translation += step[p + 3] * step[p + 3];
        }
        const double shift = radius * std::sqrt(rotation) + std::sqrt(translation);
        for (unsigned p = 0; p < 6; p++)
        {
          step[p] = shift > 0 ? step[p] * stepMm / shift : 0.0;
        }
        return step;
      }

      double Dot(const Metric::DerivativeType& a, const Metric::DerivativeType& b)
      {
        double sum = 0;
        for (unsigned p = 0; p < a.Size(); p++)
        {
          sum += a[p] * b[p];
        }
        return sum;
      }

      // One level: steps of `step` mm while the metric improves, half the step after an
      // overshoot (the metric got worse, or the direction turned back) and 1.5 times it (up to
      // the first step) after a success that kept its direction, until the step is below
      // kMinimumStepShare of the level's spacing or the iteration cap. The translation's
      // gradient is noisier than the rotation's: without the regrowth a few overshoots in
      // translation left the rotation short by a degree or two (the unit tests' poses).
      double DescendLevel(const Level& level, int levelIndex, const Transform::Pointer& transform,
                          const RigidParams& params, const RunContext& context,
                          const std::vector<double>& levelWeight, int& iterations)
      {
        const Metric::Pointer metric = MakeMetric(level, transform, params.histogramBins);
        const double radius = std::max(level.sampleRadius, level.spacingMm);
        Metric::DerivativeType descent, candidate;
        double value = Evaluate(metric, &descent);
        if (!(value < std::numeric_limits<double>::infinity()))
        {
          throw Exception(ErrorKind::BadInput, "rigid registration failed: no overlap at level " +
                                                 std::to_string(levelIndex));
        }
        Parameters best = transform->GetParameters();
        Metric::DerivativeType previousStep;
        const double maxStepMm = kInitialStepShare * level.spacingMm;
        double stepMm = maxStepMm;
        iterations = 0;
        while (iterations < params.iterationsPerLevel && stepMm >= kMinimumStepShare * level.spacingMm)
        {
          const Metric::DerivativeType step = ScaledStep(descent, radius, stepMm);
          transform->UpdateTransformParameters(step);
          const double next = Evaluate(metric, &candidate);
          iterations++;
          if (next < value)
          {
            const bool turned = previousStep.Size() == step.Size() && Dot(step, previousStep) < 0;
            best = transform->GetParameters();
            value = next;
            descent = candidate;
            previousStep = step;
            stepMm = turned ? 0.5 * stepMm : std::min(kGrowth * stepMm, maxStepMm);
          }
          else
          {
            transform->SetParameters(best);
            stepMm *= 0.5;
          }
          if (context.IsCancelled())
          {
            break;
          }
          ReportProgress(context, levelWeight, levelIndex, iterations, params.iterationsPerLevel);
        }
        transform->SetParameters(best);
        return value;
      }
    }

    RigidResult RegisterOnPyramid(const Inputs& inputs, const RigidParams& params, const RunContext& context)
    {
      const Vec3& centre = inputs.rotationCentre;
      const std::vector<Level> levels = MakeLevels(inputs, params, centre);
      // Progress weighs each level by its samples.
      std::vector<double> levelWeight;
      for (const Level& level : levels)
      {
        levelWeight.push_back(std::max<double>(1, level.samples->GetNumberOfPoints()));
      }

      RigidResult result;
      const Transform::Pointer transform = StartingTransform(centre, {{0, 0, 0}});
      {
        const Metric::Pointer coarse = MakeMetric(levels[0], transform, params.histogramBins);
        const Vec3 translation = ChooseStartTranslation(
          inputs,
          [&](const Vec3& t) {
            transform->SetTranslation(Transform::OutputVectorType(t.data()));
            return Evaluate(coarse, nullptr);
          },
          context, result.initialization);
        transform->SetTranslation(Transform::OutputVectorType(translation.data()));
      }

      for (size_t l = 0; l < levels.size() && !context.IsCancelled(); l++)
      {
        int iterations = 0;
        result.metricValue =
          DescendLevel(levels[l], static_cast<int>(l), transform, params, context, levelWeight, iterations);
        result.iterationsPerLevel.push_back(iterations);
        std::ostringstream line;
        line << "rigid level " << l << ": " << levels[l].spacingMm << " mm, " << levels[l].samples->GetNumberOfPoints()
             << " samples, " << iterations << " iterations, MI " << result.metricValue;
        context.Log(LogLevel::Info, line.str());
      }
      result.transform = FromItkTransform(*transform);
      return result;
    }
  }
}
