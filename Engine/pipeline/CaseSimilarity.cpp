#include "CaseSimilarity.h"

#include "CannyEdges.h"
#include "ImageSimilarity.h"
#include "IndexBox.h"
#include "Resampling.h"

#include <algorithm>
#include <cstdint>
#include <type_traits>

namespace disc
{
  namespace
  {
    // Voxels kept around the valid region's box, so that Canny's smoothing (variance 2 mm^2)
    // sees the neighbourhood of the region's border.
    constexpr int kEdgeMargin = 4;

    // Three 3-D Canny filters on a 512x512 CBCT took longer than a GPU registration: wider
    // slices are measured on in-plane block means, at most about this many voxels across.
    constexpr int kMaxMeasuredWidth = 256;

    int InPlaneFactor(const Geometry& g)
    {
      const int widest = std::max(g.size[0], g.size[1]);
      return (widest + kMaxMeasuredWidth - 1) / kMaxMeasuredWidth;
    }

    // Means of f x f in-plane blocks (the last incomplete row and column dropped); a mask keeps
    // the blocks it covers whole.
    template <typename T>
    Volume<T> InPlaneBlocks(const Volume<T>& in, int f)
    {
      Geometry g = in.geometry;
      g.size = {{in.geometry.size[0] / f, in.geometry.size[1] / f, in.geometry.size[2]}};
      g.spacing = {{in.geometry.spacing[0] * f, in.geometry.spacing[1] * f, in.geometry.spacing[2]}};
      g.origin = in.geometry.IndexToPoint({{(f - 1) / 2.0, (f - 1) / 2.0, 0}});
      Volume<T> out(g, T());
      for (int k = 0; k < g.size[2]; k++)
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
          {
            double sum = 0;
            bool all = true;
            for (int b = 0; b < f; b++)
              for (int a = 0; a < f; a++)
              {
                const T v = in.At(i * f + a, j * f + b, k);
                sum += v;
                all = all && v != T();
              }
            if constexpr (std::is_same_v<T, uint8_t>)
            {
              out.At(i, j, k) = all ? 1 : 0;
            }
            else
            {
              out.At(i, j, k) = static_cast<T>(sum / (f * f));
            }
          }
      return out;
    }

    SimilarityScores Scores(const Image& ct, const Image& cbct, const Mask& cbctEdges, const Mask& region)
    {
      SimilarityScores s;
      s.nmi = NormalisedMutualInformation(ct, cbct, region);
      s.edgeRmse = EdgeMapRmse(CannyEdges(ct), cbctEdges, region);
      return s;
    }
  }

  CaseSimilarity MeasureCaseSimilarity(const Image& ct, const Image& cbct, const CaseResult& result)
  {
    // Only the valid region's box is measured: a CBCT's field of view may fill a small part of its grid.
    const IndexBox box = Grown(BoundingBox(result.valid), kEdgeMargin, cbct.geometry);
    Image boxCbct = Crop(cbct, box);
    Image rigidCt = ResampleRigid(ct, boxCbct.geometry, result.rigid.transform);
    Image deformedCt = Crop(result.deformedCt, box);
    Mask region = Crop(result.valid, box);
    if (const int f = InPlaneFactor(boxCbct.geometry); f > 1)
    {
      boxCbct = InPlaneBlocks(boxCbct, f);
      rigidCt = InPlaneBlocks(rigidCt, f);
      deformedCt = InPlaneBlocks(deformedCt, f);
      region = InPlaneBlocks(region, f);
    }
    const Mask cbctEdges = CannyEdges(boxCbct);
    CaseSimilarity similarity;
    similarity.rigid = Scores(rigidCt, boxCbct, cbctEdges, region);
    similarity.deformed = Scores(deformedCt, boxCbct, cbctEdges, region);
    return similarity;
  }
}
