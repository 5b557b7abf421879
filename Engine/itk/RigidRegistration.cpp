#include "RigidRegistration.h"

#include "Exception.h"
#include "ImageStatistics.h"
#include "IndexBox.h"
#include "ItkBridge.h"

#include <itkCommand.h>
#include <itkImageMaskSpatialObject.h>
#include <itkImageRegistrationMethodv4.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkRegistrationParameterScalesFromPhysicalShift.h>
#include <itkGradientDescentLineSearchOptimizerv4.h>
#include <itkShrinkImageFilter.h>
#include <itkVersorRigid3DTransform.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace disc
{
  namespace
  {
    using Transform = itk::VersorRigid3DTransform<double>;
    using Optimizer = itk::GradientDescentLineSearchOptimizerv4;
    using Metric = itk::MattesMutualInformationImageToImageMetricv4<ItkImage, ItkImage>;
    using Method = itk::ImageRegistrationMethodv4<ItkImage, ItkImage, Transform>;
    using SpatialMask = itk::ImageMaskSpatialObject<3>;

    // Outliers (a CBCT's truncation band at thousands of HU) would squeeze the tissue into a
    // few histogram bins: both images are clamped to their 0.5% .. 99.5% quantiles first.
    constexpr double kLowQuantile = 0.005;
    constexpr double kHighQuantile = 0.995;
    constexpr int kSamplingSeed = 20121;
    constexpr double kMinimumSamples = 20000;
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

    // The starting transform (centred on the fixed body centroid) and its name.
    Transform::Pointer ChooseStart(const Image& fixedImage, const Mask* fixedMask,
                                   const std::array<float, 2>& fixedWindow, const Image& movingImage,
                                   const std::array<float, 2>& movingWindow,
                                   const ItkImage::Pointer& coarseFixed, const ItkImage::Pointer& moving,
                                   const SpatialMask::Pointer& mask, int bins, const RunContext& context,
                                   std::string& initialization)
    {
      // The starting point: already in one frame, body centroids, or grid centres.
      const Vec3 fixedCentroid = WeightedCentroid(fixedImage, fixedMask, fixedWindow[0], fixedWindow[1]);
      const Vec3 movingCentroid = WeightedCentroid(movingImage, nullptr, movingWindow[0], movingWindow[1]);
      const Vec3 fixedCentre = GridCentre(fixedImage.geometry);
      const Vec3 movingCentre = GridCentre(movingImage.geometry);
      struct Candidate
      {
        const char* name;
        Vec3 translation;
      };
      const Candidate candidates[] = {
        {"identity", {{0, 0, 0}}},
        {"centroids", {{movingCentroid[0] - fixedCentroid[0], movingCentroid[1] - fixedCentroid[1],
                        movingCentroid[2] - fixedCentroid[2]}}},
        {"centres", {{movingCentre[0] - fixedCentre[0], movingCentre[1] - fixedCentre[1],
                      movingCentre[2] - fixedCentre[2]}}}};
      Transform::Pointer transform;
      double best = std::numeric_limits<double>::infinity();
      Vec3 bestTranslation{{0, 0, 0}};
      auto consider = [&](const char* name, const Vec3& translation) {
        auto t = StartingTransform(fixedCentroid, translation);
        const double value = StartingMetric(coarseFixed, moving, mask, t, bins);
        if (value < best)
        {
          best = value;
          transform = t;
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
             << candidate.translation[1] << ", " << candidate.translation[2] << " mm, MI " << value;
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
      {
        std::ostringstream line;
        line << "rigid start after the translation search: " << bestTranslation[0] << ", " << bestTranslation[1]
             << ", " << bestTranslation[2] << " mm, MI " << best;
        context.Log(LogLevel::Info, line.str());
      }
      if (!transform)
      {
        throw Exception(ErrorKind::BadInput,
                        "rigid registration: the CT and the CBCT do not overlap from any starting point");
      }
      return transform;
    }
  }

  RigidResult RegisterRigid(const Image& fullFixed, const Mask* fullMask, const Image& movingImage,
                            const RigidParams& params, const RunContext& context)
  {
    const auto start = std::chrono::steady_clock::now();
    // Only the mask's bounding box matters (a CBCT's field of view may fill a small part of
    // its grid): cropping saves most of the smoothing, shrinking and sampling.
    const IndexBox box = fullMask ? BoundingBox(*fullMask) : IndexBox{};
    const Image fixedImage = fullMask ? Crop(fullFixed, box) : fullFixed;
    const Mask croppedMask = fullMask ? Crop(*fullMask, box) : Mask();
    const Mask* fixedMask = fullMask ? &croppedMask : nullptr;
    const auto fixedWindow = IntensityQuantiles(fixedImage, fixedMask, kLowQuantile, kHighQuantile);
    const auto movingWindow = IntensityQuantiles(movingImage, nullptr, kLowQuantile, kHighQuantile);
    auto fixed = ToItk(Clamped(fixedImage, fixedWindow[0], fixedWindow[1]));
    auto moving = ToItk(Clamped(movingImage, movingWindow[0], movingWindow[1]));

    SpatialMask::Pointer mask;
    if (fixedMask)
    {
      mask = SpatialMask::New();
      mask->SetImage(ToItk(*fixedMask));
      mask->Update();
    }

    const int levels = params.levels;
    auto shrink = itk::ShrinkImageFilter<ItkImage, ItkImage>::New();
    shrink->SetInput(fixed);
    shrink->SetShrinkFactors(ShrinkOfLevel(0, levels));
    shrink->Update();

    RigidResult result;
    const Transform::Pointer transform =
      ChooseStart(fixedImage, fixedMask, fixedWindow, movingImage, movingWindow, shrink->GetOutput(), moving,
                  mask, params.histogramBins, context, result.initialization);

    auto metric = Metric::New();
    metric->SetNumberOfHistogramBins(params.histogramBins);
    metric->SetUseMovingImageGradientFilter(false);
    metric->SetUseFixedImageGradientFilter(false);
    if (mask)
    {
      metric->SetFixedImageMask(mask);
    }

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

    Method::ShrinkFactorsArrayType shrinkFactors(levels);
    Method::SmoothingSigmasArrayType sigmas(levels);
    for (int level = 0; level < levels; level++)
    {
      shrinkFactors[level] = ShrinkOfLevel(level, levels);
      sigmas[level] = shrinkFactors[level] > 1 ? 0.5 * shrinkFactors[level] : 0.0;
    }
    // The sampling fraction, but never fewer than kMinimumSamples samples inside the mask: on a
    // small image a fraction alone leaves the histogram too noisy to register.
    size_t maskCount = fixedImage.voxels.size();
    if (fixedMask)
    {
      maskCount = static_cast<size_t>(std::count(fixedMask->voxels.begin(), fixedMask->voxels.end(), 1));
    }
    Method::MetricSamplingPercentageArrayType samplingPerLevel(levels);
    for (int level = 0; level < levels; level++)
    {
      const double voxels = std::max(1.0, maskCount / std::pow(static_cast<double>(shrinkFactors[level]), 3));
      samplingPerLevel[level] = std::min(1.0, std::max(params.samplingFraction, kMinimumSamples / voxels));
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
    method->SetMetricSamplingPercentagePerLevel(samplingPerLevel);
    method->MetricSamplingReinitializeSeed(kSamplingSeed);

    // The scales estimator turns each gradient step into a physical shift of at most one voxel
    // of the level; the line search then scales that step by 0..2.
    double minSpacing = fixedImage.geometry.spacing[0];
    for (double s : fixedImage.geometry.spacing)
    {
      minSpacing = std::min(minSpacing, s);
    }
    method->AddObserver(itk::MultiResolutionIterationEvent(), [&](const itk::EventObject&) {
      const double voxel = minSpacing * shrinkFactors[method->GetCurrentLevel()];
      optimizer->SetMaximumStepSizeInPhysicalUnits(voxel);
      result.iterationsPerLevel.push_back(0);
    });

    // Progress weighs each level by its number of voxels.
    std::vector<double> levelWeight(levels);
    double totalWeight = 0;
    for (int level = 0; level < levels; level++)
    {
      levelWeight[level] = 1.0 / std::pow(static_cast<double>(shrinkFactors[level]), 3);
      totalWeight += levelWeight[level];
    }
    optimizer->AddObserver(itk::IterationEvent(), [&](const itk::EventObject&) {
      const int level = static_cast<int>(method->GetCurrentLevel());
      const int iteration = static_cast<int>(optimizer->GetCurrentIteration()) + 1;
      result.iterationsPerLevel.back() = iteration;
      if (context.IsCancelled())
      {
        optimizer->StopOptimization();
        return;
      }
      double done = 0;
      for (int l = 0; l < level; l++)
      {
        done += levelWeight[l];
      }
      done += levelWeight[level] * iteration / params.iterationsPerLevel;
      context.Report(Stage::Rigid, done / totalWeight, level, iteration);
    });

    try
    {
      method->Update();
    }
    catch (const itk::ExceptionObject& e)
    {
      throw Exception(ErrorKind::BadInput, "rigid registration failed: " + OneLine(e.GetDescription()));
    }
    if (context.IsCancelled())
    {
      throw Exception(ErrorKind::Cancelled, "cancelled during the rigid registration");
    }

    result.transform = FromItkTransform(*method->GetTransform());
    result.metricValue = optimizer->GetValue();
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
