#include "CaseSimilarity.h"

#include "CannyEdges.h"
#include "ImageSimilarity.h"
#include "InPlaneBlocks.h"
#include "IndexBox.h"
#include "Resampling.h"

#include <algorithm>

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
      boxCbct = InPlaneBlockMeans(boxCbct, f);
      rigidCt = InPlaneBlockMeans(rigidCt, f);
      deformedCt = InPlaneBlockMeans(deformedCt, f);
      region = InPlaneBlocksAllSet(region, f);
    }
    const Mask cbctEdges = CannyEdges(boxCbct);
    CaseSimilarity similarity;
    similarity.rigid = Scores(rigidCt, boxCbct, cbctEdges, region);
    similarity.deformed = Scores(deformedCt, boxCbct, cbctEdges, region);
    return similarity;
  }
}
