#include "DiscMaskCensus.h"

#include "PointwiseMath.h"

namespace disc
{
  Volume<uint8_t> DiscMaskReasons(const Image& fixed, const Image& warped, const Mask& valid,
                                  const std::array<int, 3>& r, double hu0, double aMin, double aMax)
  {
    const Geometry& g = fixed.geometry;
    const auto& size = g.size;
    Volume<uint8_t> reasons(g, MaskReason_NotValid);
    for (int k = 0; k < size[2]; k++)
      for (int j = 0; j < size[1]; j++)
        for (int i = 0; i < size[0]; i++)
        {
          const size_t centre = g.Index(i, j, k);
          if (!valid.voxels[centre])
          {
            continue;
          }
          // The patch moments over valid voxels, as the engine's box sums take them.
          double n = 0, sumM = 0, sumM2 = 0, sumS = 0, sumS2 = 0;
          for (int z = std::max(0, k - r[2]); z <= std::min(size[2] - 1, k + r[2]); z++)
            for (int y = std::max(0, j - r[1]); y <= std::min(size[1] - 1, j + r[1]); y++)
              for (int x = std::max(0, i - r[0]); x <= std::min(size[0] - 1, i + r[0]); x++)
              {
                const size_t v = g.Index(x, y, z);
                if (!valid.voxels[v])
                {
                  continue;
                }
                const double m = warped.voxels[v], s = fixed.voxels[v];
                n++;
                sumM += m;
                sumM2 += m * m;
                sumS += s;
                sumS2 += s * s;
              }
          float a = 1, b = 0;
          const bool patchOk = PatchCoefficients(n, sumM, sumM2, sumS, sumS2, a, b);
          uint8_t why = 0;
          if (!patchOk)
          {
            why |= MaskReason_Degenerate;
          }
          if (IsMasked(true, 1.0f, warped.voxels[centre], fixed.voxels[centre], static_cast<float>(hu0), 0.0f, 2.0f))
          {
            why |= MaskReason_HuDifference;  // only the HU0 test can fire with a = 1 in [0, 2]
          }
          if (patchOk && IsMasked(true, a, 0.0f, 0.0f, 1.0f, static_cast<float>(aMin), static_cast<float>(aMax)))
          {
            why |= MaskReason_AOutOfRange;  // only the a test can fire with no HU difference
          }
          reasons.voxels[centre] = why;
        }
    return reasons;
  }

  MaskCensus CountMaskReasons(const Volume<uint8_t>& reasons, const Mask& region)
  {
    MaskCensus c;
    for (size_t v = 0; v < reasons.voxels.size(); v++)
    {
      const uint8_t why = reasons.voxels[v];
      if (!region.voxels[v] || (why & MaskReason_NotValid))
      {
        continue;
      }
      c.valid++;
      c.masked += why != 0;
      c.degenerate += (why & MaskReason_Degenerate) != 0;
      c.huDifference += (why & MaskReason_HuDifference) != 0;
      c.aOutOfRange += (why & MaskReason_AOutOfRange) != 0;
      c.onlyHuDifference += why == MaskReason_HuDifference;
      c.onlyAOutOfRange += why == MaskReason_AOutOfRange;
    }
    return c;
  }
}
