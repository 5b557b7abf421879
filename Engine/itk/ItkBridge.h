#pragma once
// The one place where disc volumes and ITK images meet (private to disc_itk). Geometry maps
// one to one: ITK's direction matrix, like disc::Geometry's, has the axis unit vectors (LPS)
// as columns.
#include "Volume.h"

#include <itkImage.h>
#include <itkVector.h>

#include <string>

namespace disc
{
  using ItkImage = itk::Image<float, 3>;
  using ItkMask = itk::Image<unsigned char, 3>;
  using ItkField = itk::Image<itk::Vector<float, 3>, 3>;  // vectors in LPS mm

  Geometry GeometryOf(const itk::ImageBase<3>& image);
  // Sets regions, spacing, origin and direction; the caller allocates.
  void SetGeometry(itk::ImageBase<3>& image, const Geometry& geometry);

  // An allocated image of `geometry`, voxels not initialised (for a caller that fills the buffer).
  ItkImage::Pointer NewItkImage(const Geometry& geometry);
  ItkImage::Pointer ToItk(const Image& image);
  ItkMask::Pointer ToItk(const Mask& mask);
  ItkField::Pointer ToItkLps(const DisplacementField& field);

  Image FromItk(const ItkImage& image);
  Mask FromItk(const ItkMask& mask);
  DisplacementField FromItkLps(const ItkField& field);

  // An ITK exception's description on one line and without heap addresses, for messages.
  std::string OneLine(const std::string& text);
}
