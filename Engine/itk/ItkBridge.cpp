#include "ItkBridge.h"

#include <algorithm>
#include <cstdint>
#include <regex>

namespace disc
{
  namespace
  {
    template <typename TImage>
    typename TImage::Pointer Allocate(const Geometry& g)
    {
      auto image = TImage::New();
      SetGeometry(*image, g);
      image->Allocate();
      return image;
    }

    // Scalar voxels: the buffers share the layout (x fastest), so a copy suffices.
    template <typename TItk, typename T>
    typename TItk::Pointer ScalarToItk(const Volume<T>& volume)
    {
      auto image = Allocate<TItk>(volume.geometry);
      std::copy(volume.voxels.begin(), volume.voxels.end(), image->GetBufferPointer());
      return image;
    }

    template <typename T, typename TItk>
    Volume<T> ScalarFromItk(const TItk& image)
    {
      Volume<T> volume(GeometryOf(image));
      const auto* buffer = image.GetBufferPointer();
      std::copy(buffer, buffer + volume.voxels.size(), volume.voxels.begin());
      return volume;
    }
  }

  void SetGeometry(itk::ImageBase<3>& image, const Geometry& g)
  {
    itk::ImageRegion<3> region;
    itk::ImageBase<3>::SpacingType spacing;
    itk::ImageBase<3>::PointType origin;
    itk::ImageBase<3>::DirectionType direction;
    for (unsigned r = 0; r < 3; r++)
    {
      region.SetIndex(r, 0);
      region.SetSize(r, g.size[r]);
      spacing[r] = g.spacing[r];
      origin[r] = g.origin[r];
      for (unsigned c = 0; c < 3; c++)
      {
        direction(r, c) = g.direction[r][c];
      }
    }
    image.SetRegions(region);
    image.SetSpacing(spacing);
    image.SetOrigin(origin);
    image.SetDirection(direction);
  }

  Geometry GeometryOf(const itk::ImageBase<3>& image)
  {
    const auto region = image.GetBufferedRegion();
    Geometry g;
    itk::Point<double, 3> first;
    image.TransformIndexToPhysicalPoint(region.GetIndex(), first);
    for (unsigned r = 0; r < 3; r++)
    {
      g.size[r] = static_cast<int>(region.GetSize(r));
      g.spacing[r] = image.GetSpacing()[r];
      g.origin[r] = first[r];
      for (unsigned c = 0; c < 3; c++)
      {
        g.direction[r][c] = image.GetDirection()(r, c);
      }
    }
    return g;
  }

  ItkImage::Pointer NewItkImage(const Geometry& geometry)
  {
    return Allocate<ItkImage>(geometry);
  }

  ItkImage::Pointer ToItk(const Image& image)
  {
    return ScalarToItk<ItkImage>(image);
  }

  ItkMask::Pointer ToItk(const Mask& mask)
  {
    return ScalarToItk<ItkMask>(mask);
  }

  ItkField::Pointer ToItkLps(const DisplacementField& field)
  {
    auto image = Allocate<ItkField>(field.geometry);
    auto* buffer = image->GetBufferPointer();
    const int64_t count = static_cast<int64_t>(field.geometry.VoxelCount());
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < count; i++)
    {
      const Vec3 lps = field.LpsAt(static_cast<size_t>(i));
      for (unsigned c = 0; c < 3; c++)
      {
        buffer[i][c] = static_cast<float>(lps[c]);
      }
    }
    return image;
  }

  Image FromItk(const ItkImage& image)
  {
    return ScalarFromItk<float>(image);
  }

  Mask FromItk(const ItkMask& mask)
  {
    return ScalarFromItk<uint8_t>(mask);
  }

  DisplacementField FromItkLps(const ItkField& image)
  {
    DisplacementField field(GeometryOf(image));
    const auto* buffer = image.GetBufferPointer();
    const size_t count = field.geometry.VoxelCount();
    for (size_t i = 0; i < count; i++)
    {
      const Vec3 axes = field.geometry.LpsToAxes({{buffer[i][0], buffer[i][1], buffer[i][2]}});
      for (unsigned c = 0; c < 3; c++)
      {
        field.axis[c][i] = static_cast<float>(axes[c]);
      }
    }
    return field;
  }

  std::string OneLine(const std::string& text)
  {
    // ITK names objects by their heap address ("MattesMutualInformation...(0x55d0c3a8e2f0)"):
    // meaningless to a user and a gift to an attacker.
    static const std::regex address("\\s*\\(?0x[0-9a-fA-F]+\\)?");
    std::string line = std::regex_replace(text, address, "");
    std::replace(line.begin(), line.end(), '\n', ' ');
    while (!line.empty() && line.back() == ' ')
    {
      line.pop_back();
    }
    return line;
  }
}
