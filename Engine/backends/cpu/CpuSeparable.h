#pragma once
// Separable filters along one axis of a volume: the box sums behind the patch moments
// (running sums, O(1) per voxel whatever the radius) and the Gaussian of the field.
// A volume is seen as [outer][length][inner] with `inner` contiguous, so every pass reads
// memory in order, whichever the axis.
#include <array>
#include <vector>

namespace disc
{
  // out(x) = sum of in over [x - radius, x + radius] along `axis`, clipped to the volume. T is
  // double or float; the running sums are double either way, so float only rounds what is stored.
  template <typename T>
  void BoxSumAlongAxis(const T* in, T* out, const std::array<int, 3>& size, int axis, int radius,
                       int threads);

  // The 3-D box sum of `in` into `out`, through `scratch` (all of the volume's size).
  template <typename T>
  void BoxSum3D(const std::vector<T>& in, std::vector<T>& out, std::vector<T>& scratch,
                const std::array<int, 3>& size, const std::array<int, 3>& radius, int threads);

  // out(x) = sum_t kernel[t] in(clamp(x + t - r)) along `axis`, r = kernel.size() / 2.
  void ConvolveAlongAxis(const float* in, float* out, const std::array<int, 3>& size, int axis,
                         const std::vector<float>& kernel, int threads);
}
