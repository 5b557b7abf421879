#pragma once
// The review page's pixel maths, independent of Orthanc: a volume's slice along one of its
// three index planes, window/level, checkerboard, blend, difference, colour maps, outlines and
// arrows, into an 8-bit RGB picture that ReviewApi encodes as PNG.
//
// Planes follow the volume's index axes (i, j, k) = (columns, rows, slices): axial = fixed k
// (x = i, y = j), coronal = fixed j (x = i, y = k flipped so that the last slice is on top),
// sagittal = fixed i (x = j, y = k flipped). For the usual axial acquisitions this is the
// radiological convention, head up.
#include "Volume.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace disc
{
  enum class Plane
  {
    Axial,
    Coronal,
    Sagittal
  };

  // "axial", "coronal", "sagittal"; throws Exception(BadRequest) for anything else.
  Plane ParsePlane(const std::string& text);
  const char* ToString(Plane plane);

  // Number of slices of a grid along the plane's normal axis.
  int SliceCount(const Geometry& grid, Plane plane);

  // A 2D picture of samples, row-major, y down.
  template <typename T>
  struct Slice
  {
    int width = 0;
    int height = 0;
    std::vector<T> values;

    const T& At(int x, int y) const
    {
      return values[static_cast<size_t>(y) * width + x];
    }
  };

  // Width and height (pixels) and the pixel size (mm) of a plane of `grid`.
  struct SliceShape
  {
    int width = 0;
    int height = 0;
    double pixelWidthMm = 1;
    double pixelHeightMm = 1;
  };
  SliceShape ShapeOf(const Geometry& grid, Plane plane);

  // The index (i, j, k) of pixel (x, y) of slice `index` of the plane.
  std::array<int, 3> VoxelOf(const Geometry& grid, Plane plane, int index, int x, int y);

  // The slice of `to` at the patient position (LPS) of slice `index` of `from`, both on the same
  // plane: the centre of that slice, along `to`'s normal axis, rounded and kept inside `to`'s
  // slices. How the CT's slice follows the CBCT's on the review page.
  int SliceAtSamePosition(const Geometry& from, Plane plane, int index, const Geometry& to);

  // Slice `index` of the plane; throws Exception(BadRequest) when it is outside the volume.
  template <typename T>
  Slice<T> ExtractSlice(const Volume<T>& volume, Plane plane, int index);

  using Rgb = std::array<uint8_t, 3>;

  struct RgbPicture
  {
    int width = 0;
    int height = 0;
    std::vector<uint8_t> pixels;  // RGB, row-major, y down

    RgbPicture() = default;
    RgbPicture(int w, int h) :
      width(w),
      height(h),
      pixels(static_cast<size_t>(w) * h * 3, 0)
    {
    }
    Rgb Get(int x, int y) const;
    void Set(int x, int y, const Rgb& colour);
  };

  // Display window: values at centre - width/2 are black, at centre + width/2 white.
  struct Window
  {
    double centre = 40;
    double width = 400;
  };

  // 0..255, linear within the window, clamped outside; a width <= 0 acts as a threshold.
  uint8_t WindowLevel(double value, const Window& window);

  template <typename T>
  RgbPicture Greyscale(const Slice<T>& slice, const Window& window);

  // Tiles of `tile` pixels alternating between a (the tile at the origin) and b; same sizes.
  RgbPicture Checkerboard(const RgbPicture& a, const RgbPicture& b, int tile);

  // (1 - weight) a + weight b, weight in [0, 1].
  RgbPicture Blend(const RgbPicture& a, const RgbPicture& b, double weight);

  // t in [-1, 1] (clamped): blue at -1, white at 0, red at +1.
  Rgb DivergingColour(double t);

  // t in [0, 1] (clamped): dark blue, through cyan, green and yellow, to red.
  Rgb SequentialColour(double t);

  // a - b at each pixel through DivergingColour, +-range at full colour.
  template <typename A, typename B>
  RgbPicture Difference(const Slice<A>& a, const Slice<B>& b, double range);

  // The Jacobian determinant through DivergingColour centred on 1 (log2 scale: `octaves` = 1
  // makes a halving full blue and a doubling full red); det J <= 0 (folding) is kFoldedColour
  // (magenta, a colour the diverging map never takes).
  RgbPicture JacobianPicture(const Slice<float>& determinant, double octaves);
  extern const Rgb kFoldedColour;

  // `over` painted onto `base` with `opacity` where `where` is non-zero (or everywhere when
  // `where` is empty).
  void Overlay(RgbPicture& base, const RgbPicture& over, double opacity, const Slice<uint8_t>* where = nullptr);

  // The magnitude (mm) of the in-plane-and-through-plane displacement through SequentialColour,
  // full scale at `maxMm`.
  RgbPicture MagnitudePicture(const Slice<float>& magnitude, double maxMm);

  // The boundary pixels of a mask (set, with a 4-neighbour unset or the picture's edge) in `colour`.
  void DrawOutline(RgbPicture& picture, const Slice<uint8_t>& mask, const Rgb& colour);

  // A straight line between two pixel positions (clipped to the picture).
  void DrawLine(RgbPicture& picture, double x0, double y0, double x1, double y1, const Rgb& colour);

  // Arrows every `step` pixels from each pixel centre along scale * (dx, dy) pixels, with a small
  // head; none where that is under half a pixel.
  void DrawArrows(RgbPicture& picture, const Slice<float>& dx, const Slice<float>& dy, int step, double scale,
                  const Rgb& colour);
}
