#pragma once
// How well the CT matches the CBCT before and after the deformable stage, on the case's valid
// region (CBCT field of view AND CT coverage): NMI and the Canny edge-map RMSE of the CT after
// the rigid stage and of the deformed CT, each against the CBCT (slices wider than 256 voxels on
// in-plane block means, so that the measure stays small beside a GPU registration). The job stores them with the
// result (Metrics.Similarity) for the review station's table; the metrics are the test bed's.
#include "RegisterCase.h"

#include <cmath>

namespace disc
{
  struct SimilarityScores
  {
    double nmi = NAN;       // ImageSimilarity.h, -1000..1000 HU in 64 bins
    double edgeRmse = NAN;  // CannyEdges.h, its fixed settings
  };

  struct CaseSimilarity
  {
    SimilarityScores rigid;     // the CT through the rigid transform only
    SimilarityScores deformed;  // the CT through the composite mapping (result.deformedCt)
  };

  // `ct` and `cbct`: the case's inputs; `result`: what RegisterCase made of them.
  CaseSimilarity MeasureCaseSimilarity(const Image& ct, const Image& cbct, const CaseResult& result);
}
