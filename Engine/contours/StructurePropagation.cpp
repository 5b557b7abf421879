#include "StructurePropagation.h"

#include "ContourExtraction.h"
#include "ContourRasterizer.h"
#include "RegionClipping.h"

#include <algorithm>
#include <cmath>

namespace disc
{
  namespace
  {
    // The part of the CT lattice (same spacing, directions and voxel centres) that holds the
    // structure, with two voxels of background in-plane. It may reach beyond the CT grid: planning
    // contours are sometimes drawn on slices the CT series no longer has.
    Geometry StructureGrid(const std::vector<PlanarContour>& contours, const Geometry& ctGrid)
    {
      Vec3 low{{1e300, 1e300, 1e300}}, high{{-1e300, -1e300, -1e300}};
      for (const auto& contour : contours)
      {
        for (const auto& point : contour.points)
        {
          const Vec3 index = ctGrid.PointToIndex(point);
          for (int a = 0; a < 3; a++)
          {
            low[a] = std::min(low[a], index[a]);
            high[a] = std::max(high[a], index[a]);
          }
        }
      }
      const int margin[3] = {2, 2, 0};
      Vec3 first{};
      Geometry grid = ctGrid;
      for (int a = 0; a < 3; a++)
      {
        const double start = a == 2 ? std::round(low[a]) : std::floor(low[a]) - margin[a];
        const double end = a == 2 ? std::round(high[a]) : std::ceil(high[a]) + margin[a];
        first[a] = start;
        grid.size[a] = static_cast<int>(end - start) + 1;
      }
      grid.origin = ctGrid.IndexToPoint(first);
      return grid;
    }
  }

  Structure PropagateStructure(const Structure& ctStructure, const Geometry& ctGrid,
                               const DisplacementField& field, const RigidTransform& cbctToCt,
                               const PropagationOptions& options, PropagationReport* report)
  {
    PropagationReport counts;
    Structure propagated = ctStructure;
    propagated.generationAlgorithm = "AUTOMATIC";
    propagated.contours.clear();
    std::vector<PlanarContour> polygons;
    for (const auto& contour : ctStructure.contours)
    {
      if (contour.points.size() >= 3)
      {
        polygons.push_back(contour);
      }
    }
    if (!polygons.empty())
    {
      const Mask ctLabel = RasterizeContours(polygons, StructureGrid(polygons, ctGrid));
      Mask cbctLabel = WarpLabel(ctLabel, field, cbctToCt, options.method);
      if (options.clipRegion != nullptr)
      {
        const ClipCount clipped = ClipLabel(cbctLabel, *options.clipRegion);
        counts.voxelsPropagated = clipped.before;
        counts.voxelsKept = clipped.after;
      }
      else
      {
        for (uint8_t v : cbctLabel.voxels)
        {
          counts.voxelsPropagated += v != 0;
        }
        counts.voxelsKept = counts.voxelsPropagated;
      }
      propagated.contours = ExtractContours(cbctLabel, 1, options.minimumAreaMm2);
    }
    if (report != nullptr)
    {
      *report = counts;
    }
    return propagated;
  }
}
