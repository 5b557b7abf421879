#pragma once
// The steps the two rigid methods share, and the two methods (private to disc_itk's
// RigidRegistration*.cpp).
#include "IndexBox.h"
#include "ItkBridge.h"
#include "RigidRegistration.h"

#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkVersorRigid3DTransform.h>

#include <array>
#include <functional>
#include <string>

namespace disc
{
  namespace rigid
  {
    using Transform = itk::VersorRigid3DTransform<double>;
    using Metric = itk::MattesMutualInformationImageToImageMetricv4<ItkImage, ItkImage>;

    // Outliers (a CBCT's truncation band at thousands of HU) would squeeze the tissue into a
    // few histogram bins: both images are clamped to their 0.5% .. 99.5% quantiles first.
    constexpr double kLowQuantile = 0.005;
    constexpr double kHighQuantile = 0.995;
    constexpr int kSamplingSeed = 20121;

    using Window = std::array<float, 2>;

    // The fixed image's part in its mask's bounding box (a CBCT's field of view may fill a small
    // part of its grid; the box is read in place, a copy would cost more than the pyramid), the
    // moving image, the windows both are clamped to, and the rotation centre of every start: the
    // fixed image's body centroid.
    struct Inputs
    {
      const Image* fixed = nullptr;
      IndexBox fixedBox;    // the whole grid without a mask
      Geometry fixedGrid;   // the box's voxels, each at its LPS position
      Mask croppedMask;
      const Mask* mask = nullptr;  // &croppedMask (on fixedGrid), or null when the caller gave no mask
      const Image* moving = nullptr;
      Window fixedWindow{};
      Window movingWindow{};
      Vec3 rotationCentre{};
    };
    void PrepareInputs(const Image& fixed, const Mask* fixedMask, const Image& moving, Inputs& inputs);

    // The metric of a start (translation, mm, with the rotation centre fixed); +inf where it
    // cannot be evaluated (too little overlap).
    using StartMetric = std::function<double(const Vec3& translation)>;

    // The starting translation: the best by `metric`, weighted by the share of the fixed image
    // each start overlaps, of the identity (images already share a
    // frame), the alignment of the intensity-weighted body centroids and of the grid centres
    // (frames far apart), then of a grid of translations up to +-20 mm around it (set-up errors
    // beyond the descent's capture range). Names the chosen candidate in `initialization`;
    // throws BadInput when no start can be evaluated.
    Vec3 ChooseStartTranslation(const Inputs& inputs, const StartMetric& metric,
                                const RunContext& context, std::string& initialization);

    Transform::Pointer StartingTransform(const Vec3& centre, const Vec3& translation);
    RigidTransform FromItkTransform(const Transform& transform);


    // Progress of a level's iteration, each level weighted by `levelWeight` (its share of the work).
    void ReportProgress(const RunContext& context, const std::vector<double>& levelWeight, int level,
                        int iteration, int iterationCap);

    // The previous stage: ITK's multi-resolution method on the full-resolution images.
    RigidResult RegisterFullResolution(const Inputs& inputs, const RigidParams& params,
                                       const RunContext& context);
    // The default stage: every level on block-averaged copies of both images.
    RigidResult RegisterOnPyramid(const Inputs& inputs, const RigidParams& params,
                                  const RunContext& context);
  }
}
