// Polygon rasterisation and ITK re-extraction on known shapes: counts, areas and positions, holes,
// and extraction followed by rasterisation giving back the same mask.
#include "ContourExtraction.h"
#include "ContourRasterizer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace disc
{
  namespace
  {
    Geometry Grid(bool oblique)
    {
      Geometry g;
      g.size = {{40, 36, 5}};
      g.spacing = {{0.8, 1.2, 2.0}};
      g.origin = {{-10, 5, 40}};
      if (oblique)
      {
        const double a = 30 * M_PI / 180;
        g.direction = {{{{std::cos(a), 0, std::sin(a)}}, {{0, 1, 0}}, {{-std::sin(a), 0, std::cos(a)}}}};
      }
      return g;
    }

    // A circle of `radius` mm about the in-plane point (ci, cj) (index units) of slice k.
    PlanarContour Circle(const Geometry& g, int k, double ci, double cj, double radius, int points = 90)
    {
      PlanarContour contour;
      for (int p = 0; p < points; p++)
      {
        const double t = 2 * M_PI * p / points;
        contour.points.push_back(g.IndexToPoint(
            {{ci + radius * std::cos(t) / g.spacing[0], cj + radius * std::sin(t) / g.spacing[1], static_cast<double>(k)}}));
      }
      return contour;
    }

    struct Moments
    {
      size_t count = 0;
      Vec3 centroid{{0, 0, 0}};  // LPS mm
    };

    Moments Measure(const Mask& mask)
    {
      Moments m;
      const Geometry& g = mask.geometry;
      for (int k = 0; k < g.size[2]; k++)
      {
        for (int j = 0; j < g.size[1]; j++)
        {
          for (int i = 0; i < g.size[0]; i++)
          {
            if (mask.At(i, j, k) != 0)
            {
              const Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
              m.count++;
              for (int a = 0; a < 3; a++)
              {
                m.centroid[a] += p[a];
              }
            }
          }
        }
      }
      for (int a = 0; a < 3; a++)
      {
        m.centroid[a] /= static_cast<double>(m.count);
      }
      return m;
    }

    Vec3 Normal(const Geometry& g)
    {
      return {{g.direction[0][2], g.direction[1][2], g.direction[2][2]}};
    }
  }

  TEST(ContourRasterizer, FillsASquareExactly)
  {
    const Geometry g = Grid(false);
    PlanarContour square;
    for (const auto& c : {std::array<double, 2>{{10.5, 8.5}}, {{20.5, 8.5}}, {{20.5, 14.5}}, {{10.5, 14.5}}})
    {
      square.points.push_back(g.IndexToPoint({{c[0], c[1], 3.0}}));
    }
    const Mask mask = RasterizeContours({square}, g);
    const Moments m = Measure(mask);
    EXPECT_EQ(60u, m.count);  // centres i = 11..20, j = 9..14
    const Vec3 centre = g.IndexToPoint({{15.5, 11.5, 3.0}});
    for (int a = 0; a < 3; a++)
    {
      EXPECT_NEAR(centre[a], m.centroid[a], 1e-9);
    }
    EXPECT_EQ(1, mask.At(11, 9, 3));
    EXPECT_EQ(0, mask.At(10, 9, 3));
    EXPECT_EQ(0, mask.At(11, 9, 2));
  }

  TEST(ContourRasterizer, FillsADiscWithItsAreaAndCentre)
  {
    for (bool oblique : {false, true})
    {
      const Geometry g = Grid(oblique);
      const Mask mask = RasterizeContours({Circle(g, 2, 19.3, 17.6, 9.0)}, g);
      const Moments m = Measure(mask);
      const double area = m.count * g.spacing[0] * g.spacing[1];
      EXPECT_NEAR(M_PI * 81, area, 0.04 * M_PI * 81) << "oblique " << oblique;
      const Vec3 centre = g.IndexToPoint({{19.3, 17.6, 2.0}});
      for (int a = 0; a < 3; a++)
      {
        EXPECT_NEAR(centre[a], m.centroid[a], 0.15) << "oblique " << oblique;
      }
    }
  }

  TEST(ContourRasterizer, InnerContoursCutHolesAndObliqueOnesAreSkipped)
  {
    const Geometry g = Grid(false);
    const Mask outer = RasterizeContours({Circle(g, 1, 20, 18, 12)}, g);
    const Mask ring = RasterizeContours({Circle(g, 1, 20, 18, 12), Circle(g, 1, 20, 18, 5)}, g);
    const Mask inner = RasterizeContours({Circle(g, 1, 20, 18, 5)}, g);
    EXPECT_EQ(Measure(outer).count - Measure(inner).count, Measure(ring).count);
    EXPECT_EQ(0, ring.At(20, 18, 1));

    PlanarContour tilted = Circle(g, 1, 20, 18, 8);
    for (size_t p = 0; p < tilted.points.size(); p++)
    {
      tilted.points[p][2] += 0.5 * static_cast<double>(p % 10);  // spans several slices
    }
    int skipped = 0;
    const Mask none = RasterizeContours({tilted}, g, &skipped);
    EXPECT_EQ(1, skipped);
    EXPECT_EQ(0u, Measure(none).count);
  }

  TEST(ContourExtraction, DiscContourHasTheDiscsAreaAndCentre)
  {
    for (bool oblique : {false, true})
    {
      const Geometry g = Grid(oblique);
      Mask mask(g, 0);
      const double radius = 8.0;
      for (int j = 0; j < g.size[1]; j++)
      {
        for (int i = 0; i < g.size[0]; i++)
        {
          const double x = (i - 20.2) * g.spacing[0], y = (j - 16.7) * g.spacing[1];
          mask.At(i, j, 2) = x * x + y * y <= radius * radius ? 1 : 0;
        }
      }
      const std::vector<PlanarContour> contours = ExtractContours(mask);
      ASSERT_EQ(1u, contours.size());
      const double area = std::abs(ContourArea(contours[0], Normal(g)));
      EXPECT_NEAR(M_PI * radius * radius, area, 0.05 * M_PI * radius * radius) << "oblique " << oblique;
      Vec3 mean{{0, 0, 0}};
      for (const auto& p : contours[0].points)
      {
        const Vec3 index = g.PointToIndex(p);
        EXPECT_NEAR(2.0, index[2], 1e-9);  // on the slice plane
        for (int a = 0; a < 3; a++)
        {
          mean[a] += p[a] / static_cast<double>(contours[0].points.size());
        }
      }
      const Vec3 centre = g.IndexToPoint({{20.2, 16.7, 2.0}});
      for (int a = 0; a < 3; a++)
      {
        EXPECT_NEAR(centre[a], mean[a], 0.3) << "oblique " << oblique;
      }
      // Extraction then rasterisation gives the same voxels back.
      EXPECT_EQ(mask.voxels, RasterizeContours(contours, g).voxels);
    }
  }

  TEST(ContourExtraction, RingsAndSeveralPiecesComeBackExactly)
  {
    const Geometry g = Grid(false);
    Mask mask = RasterizeContours({Circle(g, 1, 14, 16, 9), Circle(g, 1, 14, 16, 3.5), Circle(g, 3, 30, 10, 4)}, g);
    mask.At(35, 30, 0) = 1;  // a single voxel
    mask.At(36, 31, 0) = 1;  // its diagonal neighbour
    const std::vector<PlanarContour> contours = ExtractContours(mask);
    EXPECT_EQ(4u, contours.size());  // ring outside + hole, the disc, the diagonal pair
    EXPECT_EQ(mask.voxels, RasterizeContours(contours, g).voxels);

    // Specks under the minimum area go.
    EXPECT_EQ(3u, ExtractContours(mask, 1, 2.0).size());
  }
}
