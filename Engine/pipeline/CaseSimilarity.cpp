#include "CaseSimilarity.h"

#include "CannyEdges.h"
#include "ImageSimilarity.h"
#include "IndexBox.h"
#include "Resampling.h"

namespace disc
{
  namespace
  {
    // Voxels kept around the valid region's box, so that Canny's smoothing (variance 2 mm^2)
    // sees the neighbourhood of the region's border.
    constexpr int kEdgeMargin = 4;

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
    const Image boxCbct = Crop(cbct, box);
    const Mask region = Crop(result.valid, box);
    const Mask cbctEdges = CannyEdges(boxCbct);
    CaseSimilarity similarity;
    similarity.rigid = Scores(ResampleRigid(ct, boxCbct.geometry, result.rigid.transform), boxCbct, cbctEdges, region);
    similarity.deformed = Scores(Crop(result.deformedCt, box), boxCbct, cbctEdges, region);
    return similarity;
  }
}
