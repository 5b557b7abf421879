#include "SliceRendering.h"

#include "Exception.h"

#include <algorithm>
#include <cmath>

namespace disc
{
  namespace
  {
    uint8_t ToByte(double v)
    {
      return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
    }

    void RequireSameSize(int w0, int h0, int w1, int h1, const char* what)
    {
      if (w0 != w1 || h0 != h1)
      {
        throw Exception(ErrorKind::Internal, std::string(what) + ": the pictures differ in size");
      }
    }

    // Piecewise linear through evenly spaced colours.
    template <size_t N>
    Rgb Ramp(const std::array<Rgb, N>& stops, double t)
    {
      t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (N - 1);
      const size_t n = std::min(static_cast<size_t>(t), N - 2);
      const double f = t - n;
      Rgb c;
      for (int channel = 0; channel < 3; channel++)
      {
        c[channel] = ToByte((1 - f) * stops[n][channel] + f * stops[n + 1][channel]);
      }
      return c;
    }
  }

  const Rgb kFoldedColour{{255, 0, 255}};

  Plane ParsePlane(const std::string& text)
  {
    if (text == "axial")
    {
      return Plane::Axial;
    }
    if (text == "coronal")
    {
      return Plane::Coronal;
    }
    if (text == "sagittal")
    {
      return Plane::Sagittal;
    }
    throw Exception(ErrorKind::BadRequest, "Unknown plane \"" + text + "\": axial, coronal or sagittal");
  }

  const char* ToString(Plane plane)
  {
    switch (plane)
    {
      case Plane::Axial:
        return "axial";
      case Plane::Coronal:
        return "coronal";
      default:
        return "sagittal";
    }
  }

  int SliceCount(const Geometry& grid, Plane plane)
  {
    switch (plane)
    {
      case Plane::Axial:
        return grid.size[2];
      case Plane::Coronal:
        return grid.size[1];
      default:
        return grid.size[0];
    }
  }

  SliceShape ShapeOf(const Geometry& grid, Plane plane)
  {
    switch (plane)
    {
      case Plane::Axial:
        return {grid.size[0], grid.size[1], grid.spacing[0], grid.spacing[1]};
      case Plane::Coronal:
        return {grid.size[0], grid.size[2], grid.spacing[0], grid.spacing[2]};
      default:
        return {grid.size[1], grid.size[2], grid.spacing[1], grid.spacing[2]};
    }
  }

  std::array<int, 3> VoxelOf(const Geometry& grid, Plane plane, int index, int x, int y)
  {
    switch (plane)
    {
      case Plane::Axial:
        return {{x, y, index}};
      case Plane::Coronal:
        return {{x, index, grid.size[2] - 1 - y}};
      default:
        return {{index, x, grid.size[2] - 1 - y}};
    }
  }

  int SliceAtSamePosition(const Geometry& from, Plane plane, int index, const Geometry& to)
  {
    Vec3 centre{{(from.size[0] - 1) / 2.0, (from.size[1] - 1) / 2.0, (from.size[2] - 1) / 2.0}};
    const int axis = plane == Plane::Axial ? 2 : plane == Plane::Coronal ? 1 : 0;
    centre[axis] = index;
    const Vec3 at = to.PointToIndex(from.IndexToPoint(centre));
    return std::clamp(static_cast<int>(std::lround(at[axis])), 0, SliceCount(to, plane) - 1);
  }

  template <typename T>
  Slice<T> ExtractSlice(const Volume<T>& volume, Plane plane, int index)
  {
    const Geometry& g = volume.geometry;
    const int count = SliceCount(g, plane);
    if (index < 0 || index >= count)
    {
      throw Exception(ErrorKind::BadRequest, std::string("Slice ") + std::to_string(index) + " is outside the " +
                                               ToString(plane) + " range 0.." + std::to_string(count - 1));
    }
    const SliceShape shape = ShapeOf(g, plane);
    Slice<T> slice;
    slice.width = shape.width;
    slice.height = shape.height;
    slice.values.resize(static_cast<size_t>(shape.width) * shape.height);
    for (int y = 0; y < shape.height; y++)
    {
      for (int x = 0; x < shape.width; x++)
      {
        const std::array<int, 3> v = VoxelOf(g, plane, index, x, y);
        slice.values[static_cast<size_t>(y) * shape.width + x] = volume.At(v[0], v[1], v[2]);
      }
    }
    return slice;
  }

  Rgb RgbPicture::Get(int x, int y) const
  {
    const size_t p = (static_cast<size_t>(y) * width + x) * 3;
    return {{pixels[p], pixels[p + 1], pixels[p + 2]}};
  }

  void RgbPicture::Set(int x, int y, const Rgb& colour)
  {
    const size_t p = (static_cast<size_t>(y) * width + x) * 3;
    pixels[p] = colour[0];
    pixels[p + 1] = colour[1];
    pixels[p + 2] = colour[2];
  }

  uint8_t WindowLevel(double value, const Window& window)
  {
    if (!std::isfinite(value))
    {
      return 0;
    }
    if (window.width <= 0)
    {
      return value > window.centre ? 255 : 0;
    }
    return ToByte((value - (window.centre - window.width / 2)) / window.width * 255.0);
  }

  template <typename T>
  RgbPicture Greyscale(const Slice<T>& slice, const Window& window)
  {
    RgbPicture picture(slice.width, slice.height);
    for (size_t n = 0; n < slice.values.size(); n++)
    {
      const uint8_t g = WindowLevel(slice.values[n], window);
      picture.pixels[3 * n] = picture.pixels[3 * n + 1] = picture.pixels[3 * n + 2] = g;
    }
    return picture;
  }

  RgbPicture Checkerboard(const RgbPicture& a, const RgbPicture& b, int tile)
  {
    RequireSameSize(a.width, a.height, b.width, b.height, "checkerboard");
    tile = std::max(1, tile);
    RgbPicture out = a;
    for (int y = 0; y < a.height; y++)
    {
      for (int x = 0; x < a.width; x++)
      {
        if (((x / tile) + (y / tile)) % 2 == 1)
        {
          out.Set(x, y, b.Get(x, y));
        }
      }
    }
    return out;
  }

  RgbPicture Blend(const RgbPicture& a, const RgbPicture& b, double weight)
  {
    RequireSameSize(a.width, a.height, b.width, b.height, "blend");
    weight = std::clamp(weight, 0.0, 1.0);
    RgbPicture out(a.width, a.height);
    for (size_t n = 0; n < a.pixels.size(); n++)
    {
      out.pixels[n] = ToByte((1 - weight) * a.pixels[n] + weight * b.pixels[n]);
    }
    return out;
  }

  Rgb DivergingColour(double t)
  {
    static const std::array<Rgb, 3> stops{{{{33, 102, 220}}, {{255, 255, 255}}, {{215, 40, 35}}}};
    return Ramp(stops, (std::isfinite(t) ? t : 0.0) / 2 + 0.5);
  }

  Rgb SequentialColour(double t)
  {
    static const std::array<Rgb, 5> stops{
      {{{20, 20, 120}}, {{0, 170, 220}}, {{40, 200, 80}}, {{250, 220, 30}}, {{220, 30, 20}}}};
    return Ramp(stops, t);
  }

  template <typename A, typename B>
  RgbPicture Difference(const Slice<A>& a, const Slice<B>& b, double range)
  {
    RequireSameSize(a.width, a.height, b.width, b.height, "difference");
    RgbPicture out(a.width, a.height);
    const double scale = range > 0 ? 1.0 / range : 0.0;
    for (int y = 0; y < a.height; y++)
    {
      for (int x = 0; x < a.width; x++)
      {
        out.Set(x, y, DivergingColour((static_cast<double>(a.At(x, y)) - b.At(x, y)) * scale));
      }
    }
    return out;
  }

  RgbPicture JacobianPicture(const Slice<float>& determinant, double octaves)
  {
    RgbPicture out(determinant.width, determinant.height);
    const double scale = octaves > 0 ? 1.0 / octaves : 0.0;
    for (int y = 0; y < out.height; y++)
    {
      for (int x = 0; x < out.width; x++)
      {
        const double det = determinant.At(x, y);
        out.Set(x, y, det <= 0 ? kFoldedColour : DivergingColour(std::log2(det) * scale));
      }
    }
    return out;
  }

  void Overlay(RgbPicture& base, const RgbPicture& over, double opacity, const Slice<uint8_t>* where)
  {
    RequireSameSize(base.width, base.height, over.width, over.height, "overlay");
    opacity = std::clamp(opacity, 0.0, 1.0);
    for (size_t n = 0; n < static_cast<size_t>(base.width) * base.height; n++)
    {
      if (where && !where->values[n])
      {
        continue;
      }
      for (int c = 0; c < 3; c++)
      {
        base.pixels[3 * n + c] = ToByte((1 - opacity) * base.pixels[3 * n + c] + opacity * over.pixels[3 * n + c]);
      }
    }
  }

  RgbPicture MagnitudePicture(const Slice<float>& magnitude, double maxMm)
  {
    RgbPicture out(magnitude.width, magnitude.height);
    const double scale = maxMm > 0 ? 1.0 / maxMm : 0.0;
    for (int y = 0; y < out.height; y++)
    {
      for (int x = 0; x < out.width; x++)
      {
        out.Set(x, y, SequentialColour(magnitude.At(x, y) * scale));
      }
    }
    return out;
  }

  void DrawOutline(RgbPicture& picture, const Slice<uint8_t>& mask, const Rgb& colour)
  {
    RequireSameSize(picture.width, picture.height, mask.width, mask.height, "outline");
    auto set = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < mask.width && y < mask.height && mask.At(x, y) != 0;
    };
    for (int y = 0; y < mask.height; y++)
    {
      for (int x = 0; x < mask.width; x++)
      {
        if (set(x, y) && !(set(x - 1, y) && set(x + 1, y) && set(x, y - 1) && set(x, y + 1)))
        {
          picture.Set(x, y, colour);
        }
      }
    }
  }

  void DrawLine(RgbPicture& picture, double x0, double y0, double x1, double y1, const Rgb& colour)
  {
    const double length = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
    const int steps = std::max(1, static_cast<int>(std::ceil(length)));
    for (int s = 0; s <= steps; s++)
    {
      const double f = static_cast<double>(s) / steps;
      const long x = std::lround(x0 + f * (x1 - x0));
      const long y = std::lround(y0 + f * (y1 - y0));
      if (x >= 0 && y >= 0 && x < picture.width && y < picture.height)
      {
        picture.Set(static_cast<int>(x), static_cast<int>(y), colour);
      }
    }
  }

  void DrawArrows(RgbPicture& picture, const Slice<float>& dx, const Slice<float>& dy, int step, double scale,
                  const Rgb& colour)
  {
    RequireSameSize(picture.width, picture.height, dx.width, dx.height, "arrows");
    RequireSameSize(dx.width, dx.height, dy.width, dy.height, "arrows");
    step = std::max(2, step);
    for (int y = step / 2; y < picture.height; y += step)
    {
      for (int x = step / 2; x < picture.width; x += step)
      {
        const double ux = scale * dx.At(x, y), uy = scale * dy.At(x, y);
        const double length = std::hypot(ux, uy);
        if (!(length >= 0.5))
        {
          continue;  // under half a pixel (or not finite): a dot would hide the image
        }
        const double tx = x + ux, ty = y + uy;
        DrawLine(picture, x, y, tx, ty, colour);
        // A head of two short strokes back from the tip, +-30 degrees.
        const double head = std::min(3.0, length / 2);
        for (double angle : {2.618, -2.618})
        {
          const double c = std::cos(angle), s = std::sin(angle);
          DrawLine(picture, tx, ty, tx + head * (c * ux - s * uy) / length, ty + head * (s * ux + c * uy) / length,
                   colour);
        }
      }
    }
  }

  template Slice<float> ExtractSlice(const Volume<float>&, Plane, int);
  template Slice<int16_t> ExtractSlice(const Volume<int16_t>&, Plane, int);
  template Slice<uint8_t> ExtractSlice(const Volume<uint8_t>&, Plane, int);
  template RgbPicture Greyscale(const Slice<float>&, const Window&);
  template RgbPicture Greyscale(const Slice<int16_t>&, const Window&);
  template RgbPicture Difference(const Slice<int16_t>&, const Slice<int16_t>&, double);
  template RgbPicture Difference(const Slice<float>&, const Slice<float>&, double);
}
