// The previous rigid stage (RigidParams::pyramid off): ITK's ImageRegistrationMethodv4 on the
// full-resolution images, shrinking and smoothing the fixed image per level, a share of its
// voxels sampled, gradient descent with a line search.
#include "Exception.h"
#include "ImageStatistics.h"
#include "RigidSteps.h"

#include <itkImageMaskSpatialObject.h>
#include <itkImageRegistrationMethodv4.h>
#include <itkGradientDescentLineSearchOptimizerv4.h>
#include <itkRegistrationParameterScalesFromPhysicalShift.h>
#include <itkShrinkImageFilter.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace disc
{
  namespace rigid
  {
    namespace
    {
      using Optimizer = itk::GradientDescentLineSearchOptimizerv4;
      using Method = itk::ImageRegistrationMethodv4<ItkImage, ItkImage, Transform>;
      using SpatialMask = itk::ImageMaskSpatialObject<3>;

      constexpr double kMinimumSamples = 20000;

      int ShrinkOfLevel(int level, int levels)
      {
        return 1 << (levels - 1 - level);
      }

      // Mattes MI of a starting transform on the coarsest grid; +inf when the overlap is too
      // small for the metric to be evaluated.
      double StartingMetric(const ItkImage::Pointer& coarseFixed, const ItkImage::Pointer& moving,
                            const SpatialMask::Pointer& mask, const Transform::Pointer& transform,
                            int bins)
      {
        auto metric = Metric::New();
        metric->SetNumberOfHistogramBins(bins);
        metric->SetUseMovingImageGradientFilter(false);
        metric->SetUseFixedImageGradientFilter(false);
        metric->SetFixedImage(coarseFixed);
        metric->SetMovingImage(moving);
        metric->SetMovingTransform(transform);
        if (mask)
        {
          metric->SetFixedImageMask(mask);
        }
        try
        {
          metric->Initialize();
          return metric->GetValue();
        }
        catch (const itk::ExceptionObject&)
        {
          return std::numeric_limits<double>::infinity();
        }
      }

      ItkImage::Pointer Shrunk(const ItkImage::Pointer& image, int factor)
      {
        auto shrink = itk::ShrinkImageFilter<ItkImage, ItkImage>::New();
        shrink->SetInput(image);
        shrink->SetShrinkFactors(factor);
        shrink->Update();
        return shrink->GetOutput();
      }

      // The sampling fraction, but never fewer than kMinimumSamples samples inside the mask: on a
      // small image a fraction alone leaves the histogram too noisy to register.
      Method::MetricSamplingPercentageArrayType SamplingPerLevel(const Inputs& inputs, const RigidParams& params,
                                                                 const Method::ShrinkFactorsArrayType& shrinks)
      {
        size_t maskCount = inputs.fixedGrid.VoxelCount();
        if (inputs.mask)
        {
          maskCount = static_cast<size_t>(std::count(inputs.mask->voxels.begin(), inputs.mask->voxels.end(), 1));
        }
        Method::MetricSamplingPercentageArrayType sampling(params.levels);
        for (int level = 0; level < params.levels; level++)
        {
          const double voxels = std::max(1.0, maskCount / std::pow(static_cast<double>(shrinks[level]), 3));
          sampling[level] = std::min(1.0, std::max(params.samplingFraction, kMinimumSamples / voxels));
        }
        return sampling;
      }

      // Gradient descent with a line search: the scales estimator turns each gradient step into a
      // physical shift of at most one voxel of the level (set per level), the line search scales
      // that step by 0..2.
      Optimizer::Pointer MakeOptimizer(const Metric::Pointer& metric, const RigidParams& params)
      {
        auto scales = itk::RegistrationParameterScalesFromPhysicalShift<Metric>::New();
        scales->SetMetric(metric);
        auto optimizer = Optimizer::New();
        optimizer->SetScalesEstimator(scales);
        optimizer->SetNumberOfIterations(params.iterationsPerLevel);
        optimizer->SetDoEstimateLearningRateOnce(false);
        optimizer->SetDoEstimateLearningRateAtEachIteration(true);
        optimizer->SetLowerLimit(0);
        optimizer->SetUpperLimit(2);
        optimizer->SetEpsilon(0.2);
        optimizer->SetMaximumLineSearchIterations(10);
        optimizer->SetConvergenceWindowSize(10);
        optimizer->SetMinimumConvergenceValue(1e-6);
        return optimizer;
      }
    }

    RigidResult RegisterFullResolution(const Inputs& inputs, const RigidParams& params,
                                       const RunContext& context)
    {
      auto fixed =
        ToItk(Clamped(Crop(*inputs.fixed, inputs.fixedBox), inputs.fixedWindow[0], inputs.fixedWindow[1]));
      auto moving = ToItk(Clamped(*inputs.moving, inputs.movingWindow[0], inputs.movingWindow[1]));
      SpatialMask::Pointer mask;
      if (inputs.mask)
      {
        mask = SpatialMask::New();
        mask->SetImage(ToItk(*inputs.mask));
        mask->Update();
      }
      const int levels = params.levels;

      RigidResult result;
      const ItkImage::Pointer coarseFixed = Shrunk(fixed, ShrinkOfLevel(0, levels));
      const Vec3& centre = inputs.rotationCentre;
      const Vec3 translation = ChooseStartTranslation(
        inputs,
        [&](const Vec3& t) {
          return StartingMetric(coarseFixed, moving, mask, StartingTransform(centre, t), params.histogramBins);
        },
        context, result.initialization);
      const Transform::Pointer transform = StartingTransform(centre, translation);

      auto metric = Metric::New();
      metric->SetNumberOfHistogramBins(params.histogramBins);
      metric->SetUseMovingImageGradientFilter(false);
      metric->SetUseFixedImageGradientFilter(false);
      if (mask)
      {
        metric->SetFixedImageMask(mask);
      }
      const Optimizer::Pointer optimizer = MakeOptimizer(metric, params);

      Method::ShrinkFactorsArrayType shrinkFactors(levels);
      Method::SmoothingSigmasArrayType sigmas(levels);
      std::vector<double> levelWeight(levels);  // progress weighs each level by its voxels
      for (int level = 0; level < levels; level++)
      {
        shrinkFactors[level] = ShrinkOfLevel(level, levels);
        sigmas[level] = shrinkFactors[level] > 1 ? 0.5 * shrinkFactors[level] : 0.0;
        levelWeight[level] = 1.0 / std::pow(static_cast<double>(shrinkFactors[level]), 3);
      }
      auto method = Method::New();
      method->SetFixedImage(fixed);
      method->SetMovingImage(moving);
      method->SetMetric(metric);
      method->SetOptimizer(optimizer);
      method->SetInitialTransform(transform);
      method->InPlaceOn();
      method->SetNumberOfLevels(levels);
      method->SetShrinkFactorsPerLevel(shrinkFactors);
      method->SetSmoothingSigmasPerLevel(sigmas);
      method->SetSmoothingSigmasAreSpecifiedInPhysicalUnits(false);
      method->SetMetricSamplingStrategy(Method::MetricSamplingStrategyEnum::RANDOM);
      method->SetMetricSamplingPercentagePerLevel(SamplingPerLevel(inputs, params, shrinkFactors));
      method->MetricSamplingReinitializeSeed(kSamplingSeed);

      const auto& spacing = inputs.fixedGrid.spacing;
      const double minSpacing = std::min({spacing[0], spacing[1], spacing[2]});
      method->AddObserver(itk::MultiResolutionIterationEvent(), [&](const itk::EventObject&) {
        optimizer->SetMaximumStepSizeInPhysicalUnits(minSpacing * shrinkFactors[method->GetCurrentLevel()]);
        result.iterationsPerLevel.push_back(0);
      });
      optimizer->AddObserver(itk::IterationEvent(), [&](const itk::EventObject&) {
        const int iteration = static_cast<int>(optimizer->GetCurrentIteration()) + 1;
        result.iterationsPerLevel.back() = iteration;
        if (context.IsCancelled())
        {
          optimizer->StopOptimization();
          return;
        }
        ReportProgress(context, levelWeight, static_cast<int>(method->GetCurrentLevel()), iteration,
                       params.iterationsPerLevel);
      });

      try
      {
        method->Update();
      }
      catch (const itk::ExceptionObject& e)
      {
        throw Exception(ErrorKind::BadInput, "rigid registration failed: " + OneLine(e.GetDescription()));
      }
      result.transform = FromItkTransform(*method->GetTransform());
      result.metricValue = optimizer->GetValue();
      return result;
    }
  }
}
