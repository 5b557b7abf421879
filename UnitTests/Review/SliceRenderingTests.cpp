// The review station's pixel maths: window/level, slice orientation, checkerboard, blend,
// colour maps, difference, Jacobian colours, outlines and arrows.
#include "Exception.h"
#include "SliceRendering.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    Geometry Grid(int nx, int ny, int nz)
    {
      Geometry g;
      g.size = {{nx, ny, nz}};
      g.spacing = {{1, 2, 3}};
      return g;
    }

    // Voxel value i + 10 j + 100 k, so that a slice's values say where they came from.
    Volume<float> Indexed(const Geometry& g)
    {
      Volume<float> v(g);
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
            v.At(i, j, k) = static_cast<float>(i + 10 * j + 100 * k);
      return v;
    }

    RgbPicture Filled(int w, int h, uint8_t value)
    {
      RgbPicture p(w, h);
      std::fill(p.pixels.begin(), p.pixels.end(), value);
      return p;
    }

    Slice<float> Constant(int w, int h, float value)
    {
      Slice<float> s;
      s.width = w;
      s.height = h;
      s.values.assign(static_cast<size_t>(w) * h, value);
      return s;
    }
  }

  TEST(WindowLevel, IsLinearInTheWindowAndClampedOutside)
  {
    const Window soft{40, 400};  // -160 .. 240 HU
    EXPECT_EQ(WindowLevel(-160, soft), 0);
    EXPECT_EQ(WindowLevel(240, soft), 255);
    EXPECT_EQ(WindowLevel(40, soft), 128);  // 127.5 rounded
    EXPECT_EQ(WindowLevel(-1000, soft), 0);
    EXPECT_EQ(WindowLevel(3000, soft), 255);
    EXPECT_EQ(WindowLevel(-60, soft), 64);  // a quarter of the way: 63.75
    EXPECT_EQ(WindowLevel(NAN, soft), 0);
  }

  TEST(WindowLevel, ZeroWidthIsAThreshold)
  {
    EXPECT_EQ(WindowLevel(10, {0, 0}), 255);
    EXPECT_EQ(WindowLevel(-10, {0, 0}), 0);
  }

  TEST(ExtractSlice, FollowsTheIndexAxesWithTheLastSliceOnTop)
  {
    const Geometry g = Grid(3, 4, 5);
    const Volume<float> v = Indexed(g);
    const Slice<float> axial = ExtractSlice(v, Plane::Axial, 2);
    ASSERT_EQ(axial.width, 3);
    ASSERT_EQ(axial.height, 4);
    EXPECT_EQ(axial.At(1, 3), 1 + 30 + 200);

    const Slice<float> coronal = ExtractSlice(v, Plane::Coronal, 1);
    ASSERT_EQ(coronal.width, 3);
    ASSERT_EQ(coronal.height, 5);
    EXPECT_EQ(coronal.At(2, 0), 2 + 10 + 400);  // top row: the last slice
    EXPECT_EQ(coronal.At(2, 4), 2 + 10);

    const Slice<float> sagittal = ExtractSlice(v, Plane::Sagittal, 2);
    ASSERT_EQ(sagittal.width, 4);
    ASSERT_EQ(sagittal.height, 5);
    EXPECT_EQ(sagittal.At(3, 1), 2 + 30 + 300);

    const SliceShape shape = ShapeOf(g, Plane::Sagittal);
    EXPECT_EQ(shape.pixelWidthMm, 2);
    EXPECT_EQ(shape.pixelHeightMm, 3);
    EXPECT_EQ(SliceCount(g, Plane::Coronal), 4);
  }

  // The CT's slice follows the CBCT's by patient position, not by the fraction of the way through.
  TEST(SliceAtSamePosition, FindsTheSliceAtTheSamePointInPatientSpace)
  {
    Geometry cbct = Grid(8, 6, 10);  // axial slices at z = -20, -17, ..., 7 (3 mm)
    cbct.origin = {{0, 0, -20}};
    Geometry ct = Grid(8, 12, 40);  // z = -50, -47, ..., 67
    ct.origin = {{0, 0, -50}};
    EXPECT_EQ(10, SliceAtSamePosition(cbct, Plane::Axial, 0, ct));  // z = -20
    EXPECT_EQ(14, SliceAtSamePosition(cbct, Plane::Axial, 4, ct));  // z = -8
    EXPECT_EQ(19, SliceAtSamePosition(cbct, Plane::Axial, 9, ct));  // z = 7
    // Coronal: rows 2 mm apart, the CT's start 5 rows (10 mm) further forward.
    ct.origin[1] = -10;
    EXPECT_EQ(8, SliceAtSamePosition(cbct, Plane::Coronal, 3, ct));
    // Slices stored feet first (k runs towards -z): the same point, counted from the other end.
    Geometry reversed = ct;
    reversed.direction[2][2] = -1;
    reversed.origin[2] = 67;
    EXPECT_EQ(29, SliceAtSamePosition(cbct, Plane::Axial, 0, reversed));  // z = -20 = 67 - 29 * 3
    // A point beyond the CT keeps its nearest slice.
    Geometry shortCt = Grid(8, 6, 4);
    shortCt.origin = {{0, 0, -5}};
    EXPECT_EQ(0, SliceAtSamePosition(cbct, Plane::Axial, 0, shortCt));
    EXPECT_EQ(3, SliceAtSamePosition(cbct, Plane::Axial, 9, shortCt));
  }

  TEST(ExtractSlice, RefusesASliceOutsideTheVolume)
  {
    const Volume<float> v = Indexed(Grid(3, 4, 5));
    EXPECT_THROW(ExtractSlice(v, Plane::Axial, 5), Exception);
    EXPECT_THROW(ExtractSlice(v, Plane::Sagittal, -1), Exception);
    EXPECT_THROW(ParsePlane("oblique"), Exception);
    EXPECT_EQ(ParsePlane("coronal"), Plane::Coronal);
  }

  TEST(Checkerboard, AlternatesTilesStartingWithTheFirstPicture)
  {
    const RgbPicture out = Checkerboard(Filled(8, 8, 10), Filled(8, 8, 200), 2);
    EXPECT_EQ(out.Get(0, 0)[0], 10);
    EXPECT_EQ(out.Get(1, 1)[0], 10);
    EXPECT_EQ(out.Get(2, 0)[0], 200);
    EXPECT_EQ(out.Get(0, 2)[1], 200);
    EXPECT_EQ(out.Get(2, 2)[2], 10);
    EXPECT_EQ(out.Get(7, 5)[0], 200);  // tile (3, 2)
    EXPECT_THROW(Checkerboard(Filled(8, 8, 0), Filled(4, 8, 0), 2), Exception);
  }

  TEST(Blend, WeighsTheSecondPicture)
  {
    EXPECT_EQ(Blend(Filled(2, 2, 0), Filled(2, 2, 200), 0.25).Get(1, 1)[0], 50);
    EXPECT_EQ(Blend(Filled(2, 2, 0), Filled(2, 2, 200), 2).Get(0, 0)[0], 200);  // clamped to 1
  }

  TEST(ColourMaps, DivergingIsWhiteAtZeroAndClamps)
  {
    EXPECT_EQ(DivergingColour(0), (Rgb{{255, 255, 255}}));
    const Rgb blue = DivergingColour(-1), red = DivergingColour(1);
    EXPECT_GT(blue[2], blue[0]);
    EXPECT_GT(red[0], red[2]);
    EXPECT_EQ(DivergingColour(-7), blue);
    EXPECT_EQ(DivergingColour(NAN), DivergingColour(0));
    const Rgb half = DivergingColour(0.5);
    EXPECT_EQ(half[0], 235);  // halfway between white and the red end (215)
  }

  TEST(ColourMaps, SequentialRunsFromDarkBlueToRed)
  {
    const Rgb low = SequentialColour(0), high = SequentialColour(1);
    EXPECT_GT(low[2], low[0]);
    EXPECT_GT(high[0], high[2]);
    EXPECT_EQ(SequentialColour(-1), low);
    EXPECT_EQ(SequentialColour(3), high);
  }

  TEST(Difference, MapsTheRangeOntoTheDivergingColours)
  {
    const RgbPicture d = Difference(Constant(2, 1, 100), Constant(2, 1, -200), 300);
    EXPECT_EQ(d.Get(0, 0), DivergingColour(1));
    EXPECT_EQ(Difference(Constant(1, 1, 5), Constant(1, 1, 5), 300).Get(0, 0), DivergingColour(0));
  }

  TEST(JacobianPicture, CentresOnOneAndMarksFolding)
  {
    Slice<float> det = Constant(5, 1, 1);
    det.values = {1.0f, 2.0f, 0.5f, 0.0f, -0.3f};
    const RgbPicture p = JacobianPicture(det, 1.0);
    EXPECT_EQ(p.Get(0, 0), DivergingColour(0));
    EXPECT_EQ(p.Get(1, 0), DivergingColour(1));   // doubling
    EXPECT_EQ(p.Get(2, 0), DivergingColour(-1));  // halving
    EXPECT_EQ(p.Get(3, 0), kFoldedColour);
    EXPECT_EQ(p.Get(4, 0), kFoldedColour);
  }

  TEST(Overlay, PaintsOnlyWhereTheMaskIsSet)
  {
    RgbPicture base = Filled(2, 1, 0);
    Slice<uint8_t> where;
    where.width = 2;
    where.height = 1;
    where.values = {1, 0};
    Overlay(base, Filled(2, 1, 200), 0.5, &where);
    EXPECT_EQ(base.Get(0, 0)[0], 100);
    EXPECT_EQ(base.Get(1, 0)[0], 0);
  }

  TEST(DrawOutline, MarksTheBoundaryOfAMaskOnly)
  {
    Slice<uint8_t> mask;
    mask.width = mask.height = 5;
    mask.values.assign(25, 0);
    for (int y = 1; y <= 3; y++)
      for (int x = 1; x <= 3; x++)
        mask.values[y * 5 + x] = 1;
    RgbPicture p(5, 5);
    const Rgb colour{{230, 40, 40}};
    DrawOutline(p, mask, colour);
    int marked = 0;
    for (int y = 0; y < 5; y++)
      for (int x = 0; x < 5; x++)
        marked += p.Get(x, y) == colour;
    EXPECT_EQ(marked, 8);
    EXPECT_NE(p.Get(2, 2), colour);
    EXPECT_EQ(p.Get(1, 1), colour);
  }

  TEST(DrawArrows, DrawsEachArrowAtItsLengthAndSkipsTinyOnes)
  {
    RgbPicture p(16, 16);
    const Rgb white{{255, 255, 255}};
    DrawArrows(p, Constant(16, 16, 2), Constant(16, 16, 0), 8, 2.0, white);  // 2 pixels, twice as long
    // Arrows start at (4, 4), (12, 4), ... and reach 4 pixels to the right.
    EXPECT_EQ(p.Get(4, 4), white);
    EXPECT_EQ(p.Get(8, 4), white);
    EXPECT_NE(p.Get(4, 6), white);
    RgbPicture none(16, 16);
    DrawArrows(none, Constant(16, 16, 0.2f), Constant(16, 16, 0.2f), 8, 1.0, white);
    EXPECT_EQ(std::count(none.pixels.begin(), none.pixels.end(), 255), 0);
  }
}
