// disc-review-timing: how long a slice change of the review station takes on a CBCT-sized case
// (512 x 512 x 134, 0.9 x 0.9 x 2 mm; a CT of the same size; a smooth field on the REG's 4 mm
// grid; two structures): building the review volumes once, then each view's slice rendered and
// PNG-encoded (zlib, TestBed's PngWriter, standing in for Orthanc's encoder), per plane. Prints
// milliseconds; a measurement for the README, not a test. Also the time of the job's similarity
// metrics (NMI, Canny edge RMSE) on the same case.
#include "CaseSimilarity.h"
#include "PngWriter.h"
#include "RegGrid.h"
#include "ReviewViews.h"
#include "ReviewVolumes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace
{
  using namespace disc;
  using Clock = std::chrono::steady_clock;

  double MsSince(Clock::time_point start)
  {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  }

  Geometry CbctGrid()
  {
    Geometry g;
    g.size = {{512, 512, 134}};
    g.spacing = {{0.9, 0.9, 2.0}};
    g.origin = {{-0.9 * 511 / 2, -0.9 * 511 / 2, -133.0}};
    return g;
  }

  Image Body(const Geometry& g, float gain)
  {
    Image image(g, -1000.0f);
    for (int k = 0; k < g.size[2]; k++)
      for (int j = 0; j < g.size[1]; j++)
        for (int i = 0; i < g.size[0]; i++)
        {
          const Vec3 p = g.IndexToPoint({{double(i), double(j), double(k)}});
          const double r = std::hypot(p[0] / 180, p[1] / 120);
          image.At(i, j, k) = r < 1 ? gain * static_cast<float>(40 + 900 * (std::hypot(p[0] - 40, p[1]) < 25)) : -1000.0f;
        }
    return image;
  }

  Structure Disc(const std::string& name, double cx, double radius, double z0, double z1)
  {
    Structure s;
    s.name = name;
    for (double z = z0; z <= z1; z += 2)
    {
      PlanarContour c;
      for (int n = 0; n < 64; n++)
      {
        const double a = 2 * M_PI * n / 64;
        c.points.push_back({{cx + radius * std::cos(a), radius * std::sin(a), z}});
      }
      s.contours.push_back(c);
    }
    return s;
  }
}

int main()
{
  const Geometry grid = CbctGrid();
  const Image ct = Body(grid, 1.0f), cbct = Body(grid, 0.9f);
  DeformableRegistrationContents reg;
  reg.grid = CoarseVectorGrid(grid, kDefaultVectorGridSpacingMm);
  for (int d = 0; d < 4; d++)
  {
    reg.preDeformation[d][d] = reg.postDeformation[d][d] = 1;
  }
  for (size_t n = 0; n < reg.grid.VoxelCount(); n++)
  {
    const double x = static_cast<double>(n % reg.grid.size[0]) / reg.grid.size[0];
    reg.vectors.insert(reg.vectors.end(), {float(3 * std::sin(6 * x)), float(2 * std::cos(4 * x)), 1.0f});
  }
  const std::vector<Structure> structures{Disc("Target", 40, 25, -40, 40), Disc("Organ", -60, 30, -60, 20)};
  ReviewInputs in;
  in.ct = &ct;
  in.cbct = &cbct;
  in.correctedCbct = &cbct;
  in.registration = &reg;
  in.ctStructures = &structures;
  in.cbctStructures = &structures;
  Clock::time_point start = Clock::now();
  const ReviewVolumes volumes = BuildReviewVolumes(in);
  std::printf("review volumes of a 512x512x134 CBCT: %.0f ms, %.0f MB held\n", MsSince(start), volumes.Bytes() / 1e6);

  // What the job adds for the table's NMI and edge RMSE (the CT as both the rigid and the
  // deformed CT, the body's box as the valid region).
  CaseResult result;
  result.deformedCt = ct;
  result.valid = Mask(grid, 0);
  for (size_t n = 0; n < ct.voxels.size(); n++)
  {
    result.valid.voxels[n] = ct.voxels[n] > -1000;
  }
  start = Clock::now();
  const CaseSimilarity similarity = MeasureCaseSimilarity(ct, cbct, result);
  std::printf("the job's similarity metrics on it: %.0f ms (NMI %.3f, edge RMSE %.3f)\n", MsSince(start),
              similarity.deformed.nmi, similarity.deformed.edgeRmse);

  std::printf("%-18s %-9s %8s %8s   (ms per slice: render + PNG, 10 slices)\n", "view", "plane", "median", "max");
  for (const std::string& view : ViewNames())
  {
    for (Plane plane : {Plane::Axial, Plane::Coronal, Plane::Sagittal})
    {
      std::vector<double> ms;
      ViewRequest r;
      r.view = view;
      r.plane = plane;
      const Geometry& g = OnCtGrid(view) ? volumes.ct.geometry : volumes.cbct.geometry;
      for (int n = 0; n < 10; n++)
      {
        r.index = SliceCount(g, plane) / 2 - 5 + n;
        start = Clock::now();
        const RgbPicture picture = RenderView(volumes, r);
        WritePng("/dev/null", picture.width, picture.height, 3, picture.pixels);
        ms.push_back(MsSince(start));
      }
      std::sort(ms.begin(), ms.end());
      std::printf("%-18s %-9s %8.1f %8.1f\n", view.c_str(), ToString(plane), ms[ms.size() / 2], ms.back());
    }
  }
  return 0;
}
