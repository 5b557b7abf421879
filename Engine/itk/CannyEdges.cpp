#include "CannyEdges.h"

#include "Exception.h"
#include "ImageSimilarity.h"

#include <itkCannyEdgeDetectionImageFilter.h>
#include <itkImage.h>

#include <algorithm>
#include <cmath>

namespace disc
{
  namespace
  {
    using ItkFloat = itk::Image<float, 3>;

    ItkFloat::Pointer Windowed(const Image& image, const CannySettings& s)
    {
      const Geometry& g = image.geometry;
      auto out = ItkFloat::New();
      ItkFloat::RegionType region;
      ItkFloat::SizeType size;
      ItkFloat::SpacingType spacing;
      ItkFloat::PointType origin;
      ItkFloat::DirectionType direction;
      for (int a = 0; a < 3; a++)
      {
        size[a] = g.size[a];
        spacing[a] = g.spacing[a];
        origin[a] = g.origin[a];
        for (int b = 0; b < 3; b++)
        {
          direction[a][b] = g.direction[a][b];
        }
      }
      region.SetSize(size);
      out->SetRegions(region);
      out->SetSpacing(spacing);
      out->SetOrigin(origin);
      out->SetDirection(direction);
      out->Allocate();
      float* buffer = out->GetBufferPointer();
      const double scale = 255.0 / (s.windowHigh - s.windowLow);
      for (size_t v = 0; v < image.voxels.size(); v++)
      {
        buffer[v] = static_cast<float>(std::min(255.0, std::max(0.0, (image.voxels[v] - s.windowLow) * scale)));
      }
      return out;
    }
  }

  Mask CannyEdges(const Image& image, const CannySettings& settings)
  {
    image.geometry.Validate("Canny input");
    auto filter = itk::CannyEdgeDetectionImageFilter<ItkFloat, ItkFloat>::New();
    filter->SetInput(Windowed(image, settings));
    filter->SetVariance(settings.variance);
    filter->SetMaximumError(0.01);
    filter->SetLowerThreshold(settings.lowerThreshold);
    filter->SetUpperThreshold(settings.upperThreshold);
    filter->Update();
    const float* edges = filter->GetOutput()->GetBufferPointer();
    Mask out(image.geometry, 0);
    for (size_t v = 0; v < out.voxels.size(); v++)
    {
      out.voxels[v] = edges[v] > 0.5f ? 1 : 0;
    }
    return out;
  }

  double EdgeRmse(const Image& a, const Image& b, const Mask& region, const CannySettings& settings)
  {
    if (!a.geometry.SameGridAs(b.geometry) || !a.geometry.SameGridAs(region.geometry))
    {
      throw Exception(ErrorKind::BadInput, "edge RMSE: the images and the region are not on the same grid");
    }
    return EdgeMapRmse(CannyEdges(a, settings), CannyEdges(b, settings), region);
  }
}
