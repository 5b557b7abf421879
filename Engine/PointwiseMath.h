#pragma once
// The per-voxel formulas of DISC, written once and compiled for both back ends (host and
// CUDA device), so that the CPU and GPU paths evaluate the same expressions.
#include "HostDevice.h"
#include "Params.h"

#include <cmath>
#include <cstddef>

namespace disc
{
  // Patch variances below this (HU^2) count as a flat patch: a is undefined there.
  constexpr double kFlatPatchVariance = 1e-6;
  // Minimum valid voxels in a patch for its moments to mean anything.
  constexpr double kMinPatchVoxels = 2;
  // Denominators of the demons terms below this give no force.
  constexpr float kMinDemonsDenominator = 1e-9f;

  // A patch whose variance exceeds kFlatPatchVariance (n valid voxels with sums of x, x^2).
  DISC_HD inline bool PatchTextured(double n, double sum, double sum2)
  {
    if (n < kMinPatchVoxels)
    {
      return false;
    }
    const double mean = sum / n;
    return sum2 / n - mean * mean > kFlatPatchVariance;
  }

  // Eqs. 3-6: a = STD(M) / STD(S), b = E(M) - a E(S), from the sums of M, M^2, S, S^2 over the
  // n valid voxels of the patch (population moments; the ratio does not depend on the choice).
  // Returns false, leaving a and b untouched, for a degenerate patch.
  DISC_HD inline bool PatchCoefficients(double n, double sumM, double sumM2, double sumS,
                                        double sumS2, float& a, float& b)
  {
    if (n < kMinPatchVoxels)
    {
      return false;
    }
    const double meanM = sumM / n;
    const double meanS = sumS / n;
    const double varS = sumS2 / n - meanS * meanS;
    if (!(varS > kFlatPatchVariance))
    {
      return false;
    }
    double varM = sumM2 / n - meanM * meanM;
    varM = varM > 0 ? varM : 0;
    const double ratio = sqrt(varM / varS);
    a = static_cast<float>(ratio);
    b = static_cast<float>(meanM - ratio * meanS);
    return true;
  }

  // Eq. 7: the voxel's a, b are unreliable (masked) where the patch is degenerate, where the
  // deformed CT and the CBCT differ by more than HU0, or where a leaves [a_min, a_max].
  DISC_HD inline bool IsMasked(bool patchOk, float a, float warped, float fixed, float hu0,
                               float aMin, float aMax)
  {
    return !patchOk || fabsf(warped - fixed) > hu0 || a < aMin || a > aMax;
  }

  // Eq. 9: weight of a known neighbour in the fill, w = exp(-(Is(i) - Is(x))^2 / h^2).
  DISC_HD inline float FillWeight(float neighbour, float centre, float invH2)
  {
    const float d = neighbour - centre;
    return expf(-d * d * invH2);
  }

  // 1 / K for AddDemonsTerm on a level with voxel spacing (sx, sy, sz) mm: K is the mean
  // squared spacing. Computed on the host, once per level, by both back ends.
  inline float InverseDemonsNormaliser(double sx, double sy, double sz)
  {
    const double k = (sx * sx + sy * sy + sz * sz) / 3.0;
    return static_cast<float>(1.0 / k);
  }

  // One term of eq. 1 for gradient g (HU/mm): the step -diff g / (|g|^2 + diff^2 / K), where
  // K is the mean squared spacing of the level (ITK's normaliser; K = 1 for 1 mm voxels gives
  // the paper's formula). The minus sign makes the step reduce (W - S)^2 in the pull convention.
  DISC_HD inline void AddDemonsTerm(float diff, const float g[3], float invK, float step[3])
  {
    const float denominator = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + diff * diff * invK;
    if (denominator < kMinDemonsDenominator)
    {
      return;
    }
    const float scale = -diff / denominator;
    step[0] += scale * g[0];
    step[1] += scale * g[1];
    step[2] += scale * g[2];
  }

  // Eq. 1 with the chosen forces. diff = W - S (deformed CT minus the static image), gradS and
  // gradW in HU/mm along the image axes; step in mm along the image axes. Where |diff| is below
  // minDifference there is no force: the ratio in eq. 1 is scale-free, so noise-level
  // differences over noise-level gradients (flat tissue, air) would otherwise drive steps as
  // large as real edges do and the field would drift.
  DISC_HD inline void DemonsStep(ForceType force, float diff, const float gradS[3],
                                 const float gradW[3], float invK, float minDifference,
                                 float step[3])
  {
    step[0] = step[1] = step[2] = 0;
    if (fabsf(diff) < minDifference)
    {
      return;
    }
    if (force != ForceType::Active)
    {
      AddDemonsTerm(diff, gradS, invK, step);
    }
    if (force != ForceType::Passive)
    {
      AddDemonsTerm(diff, gradW, invK, step);
    }
  }

  DISC_HD inline int ClampIndex(int i, int n)
  {
    return i < 0 ? 0 : (i >= n ? n - 1 : i);
  }

  // Trilinear interpolation at continuous index (x, y, z), clamped to the volume.
  DISC_HD inline float SampleTrilinear(const float* image, int nx, int ny, int nz, float x,
                                       float y, float z)
  {
    x = fminf(fmaxf(x, 0.0f), static_cast<float>(nx - 1));
    y = fminf(fmaxf(y, 0.0f), static_cast<float>(ny - 1));
    z = fminf(fmaxf(z, 0.0f), static_cast<float>(nz - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
    const int x1 = x0 + 1 < nx ? x0 + 1 : x0;
    const int y1 = y0 + 1 < ny ? y0 + 1 : y0;
    const int z1 = z0 + 1 < nz ? z0 + 1 : z0;
    const float fx = x - x0, fy = y - y0, fz = z - z0;
    const size_t sx = nx, sxy = static_cast<size_t>(nx) * ny;
    auto at = [&](int i, int j, int k) { return image[k * sxy + j * sx + i]; };
    const float c00 = at(x0, y0, z0) + fx * (at(x1, y0, z0) - at(x0, y0, z0));
    const float c10 = at(x0, y1, z0) + fx * (at(x1, y1, z0) - at(x0, y1, z0));
    const float c01 = at(x0, y0, z1) + fx * (at(x1, y0, z1) - at(x0, y0, z1));
    const float c11 = at(x0, y1, z1) + fx * (at(x1, y1, z1) - at(x0, y1, z1));
    const float c0 = c00 + fy * (c10 - c00);
    const float c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }

  // Central difference along one axis with clamped neighbours, per mm.
  DISC_HD inline float CentralDifference(float previous, float next, bool atLowEdge,
                                         bool atHighEdge, float spacing)
  {
    const float span = (atLowEdge || atHighEdge) ? 1.0f : 2.0f;
    return (next - previous) / (span * spacing);
  }

  // One axis of MaskedGradient: a neighbour that is missing (outside the volume or not valid)
  // is replaced by the voxel itself.
  DISC_HD inline float MaskedDifference(bool lowOk, float low, float centre, bool highOk,
                                        float high, float spacing)
  {
    return CentralDifference(lowOk ? low : centre, highOk ? high : centre, !lowOk, !highOk,
                             spacing);
  }

  // Gradient (HU/mm along the image axes) by central differences over valid neighbours only:
  // where a neighbour is outside the volume or not valid, the voxel itself stands in for it,
  // so the edge of the CBCT field of view creates no force.
  DISC_HD inline void MaskedGradient(const float* f, const unsigned char* valid, int nx, int ny,
                                     int nz, int i, int j, int k, const float spacing[3],
                                     float g[3])
  {
    const size_t sx = 1, sy = nx, sz = static_cast<size_t>(nx) * ny;
    const size_t centre = k * sz + j * sy + i;
    const int position[3] = {i, j, k};
    const int size[3] = {nx, ny, nz};
    const size_t stride[3] = {sx, sy, sz};
    for (int axis = 0; axis < 3; axis++)
    {
      const bool lowOk = position[axis] > 0 && valid[centre - stride[axis]];
      const bool highOk = position[axis] + 1 < size[axis] && valid[centre + stride[axis]];
      g[axis] = MaskedDifference(lowOk, lowOk ? f[centre - stride[axis]] : 0.0f, f[centre],
                                 highOk, highOk ? f[centre + stride[axis]] : 0.0f,
                                 spacing[axis]);
    }
  }

  // Pyramid: a level with shrink factor s has voxels of s^3 full-resolution voxels, its voxel
  // centre c sits at full-resolution index s c + (s - 1) / 2. The continuous index, in a
  // coarser level (shrink sc), of voxel i of a finer level (shrink sf), along one axis:
  DISC_HD inline float CoarseCoordinate(int fineIndex, int fineShrink, int coarseShrink)
  {
    const float fullIndex = fineIndex * fineShrink + 0.5f * (fineShrink - 1);
    return (fullIndex - 0.5f * (coarseShrink - 1)) / coarseShrink;
  }

  // A coarse voxel is valid when at least half the full-resolution voxels of its block are.
  DISC_HD inline bool CoarseVoxelValid(int validVoxels, int blockVoxels)
  {
    return 2 * validVoxels >= blockVoxels && validVoxels > 0;
  }
}
