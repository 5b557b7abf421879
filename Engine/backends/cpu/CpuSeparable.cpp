#include "CpuSeparable.h"

#include "CpuParallel.h"

#include <algorithm>
#include <cstddef>

namespace disc
{
  namespace
  {
    constexpr size_t kChunk = 256;  // contiguous voxels handled together by one task

    struct Layout
    {
      size_t outer;
      size_t length;
      size_t inner;
    };

    Layout LayoutAlong(const std::array<int, 3>& size, int axis)
    {
      const size_t nx = size[0], ny = size[1], nz = size[2];
      switch (axis)
      {
        case 0:
          return {ny * nz, nx, 1};
        case 1:
          return {nz, ny, nx};
        default:
          return {1, nz, nx * ny};
      }
    }

    // Calls task(base, stride, width) for every run of `width` <= kChunk contiguous lines.
    template <typename Task>
    void ForEachLineChunk(const Layout& layout, int threads, const Task& task)
    {
      const size_t chunks = (layout.inner + kChunk - 1) / kChunk;
      ParallelFor(static_cast<int64_t>(layout.outer * chunks), threads, [&](int64_t t) {
        const size_t o = static_cast<size_t>(t) / chunks;
        const size_t c0 = (static_cast<size_t>(t) % chunks) * kChunk;
        const size_t width = std::min(kChunk, layout.inner - c0);
        task(o * layout.length * layout.inner + c0, layout.inner, width);
      });
    }
  }

  template <typename T>
  void BoxSumAlongAxis(const T* in, T* out, const std::array<int, 3>& size, int axis, int radius,
                       int threads)
  {
    const Layout layout = LayoutAlong(size, axis);
    const long n = static_cast<long>(layout.length);
    ForEachLineChunk(layout, threads, [&](size_t base, size_t stride, size_t width) {
      double running[kChunk];
      std::fill(running, running + width, 0.0);
      for (long a = 0; a <= std::min<long>(radius, n - 1); a++)
      {
        const T* line = in + base + a * stride;
        for (size_t c = 0; c < width; c++)
        {
          running[c] += line[c];
        }
      }
      for (long a = 0; a < n; a++)
      {
        T* target = out + base + a * stride;
        std::copy(running, running + width, target);
        if (a + radius + 1 < n)
        {
          const T* entering = in + base + (a + radius + 1) * stride;
          for (size_t c = 0; c < width; c++)
          {
            running[c] += entering[c];
          }
        }
        if (a - radius >= 0)
        {
          const T* leaving = in + base + (a - radius) * stride;
          for (size_t c = 0; c < width; c++)
          {
            running[c] -= leaving[c];
          }
        }
      }
    });
  }

  template <typename T>
  void BoxSum3D(const std::vector<T>& in, std::vector<T>& out, std::vector<T>& scratch,
                const std::array<int, 3>& size, const std::array<int, 3>& radius, int threads)
  {
    BoxSumAlongAxis(in.data(), out.data(), size, 0, radius[0], threads);
    BoxSumAlongAxis(out.data(), scratch.data(), size, 1, radius[1], threads);
    BoxSumAlongAxis(scratch.data(), out.data(), size, 2, radius[2], threads);
  }

  template void BoxSumAlongAxis(const double*, double*, const std::array<int, 3>&, int, int, int);
  template void BoxSumAlongAxis(const float*, float*, const std::array<int, 3>&, int, int, int);
  template void BoxSum3D(const std::vector<double>&, std::vector<double>&, std::vector<double>&,
                         const std::array<int, 3>&, const std::array<int, 3>&, int);
  template void BoxSum3D(const std::vector<float>&, std::vector<float>&, std::vector<float>&,
                         const std::array<int, 3>&, const std::array<int, 3>&, int);

  void ConvolveAlongAxis(const float* in, float* out, const std::array<int, 3>& size, int axis,
                         const std::vector<float>& kernel, int threads)
  {
    const Layout layout = LayoutAlong(size, axis);
    const long n = static_cast<long>(layout.length);
    const long r = static_cast<long>(kernel.size() / 2);
    if (layout.inner == 1)
    {
      // Along x the lines are contiguous: convolve each row directly, kRowBlock outputs at a
      // time in the interior (each output still sums its taps in order, so the block only lets
      // the compiler use vector lanes).
      constexpr long kRowBlock = 8;
      ParallelFor(static_cast<int64_t>(layout.outer), threads, [&](int64_t o) {
        const float* row = in + o * n;
        float* target = out + o * n;
        auto clampedTap = [&](long a) {
          float sum = 0;
          for (long t = -r; t <= r; t++)
          {
            sum += kernel[t + r] * row[std::min(std::max(a + t, 0L), n - 1)];
          }
          return sum;
        };
        const long interiorEnd = n - r;  // outputs [r, n - r) need no clamping
        long a = 0;
        for (; a < std::min(r, n); a++)
        {
          target[a] = clampedTap(a);
        }
        for (; a + kRowBlock <= interiorEnd; a += kRowBlock)
        {
          float sum[kRowBlock] = {};
          for (long t = -r; t <= r; t++)
          {
            const float w = kernel[t + r];
            const float* source = row + a + t;
            for (long c = 0; c < kRowBlock; c++)
            {
              sum[c] += w * source[c];
            }
          }
          std::copy(sum, sum + kRowBlock, target + a);
        }
        for (; a < n; a++)
        {
          target[a] = clampedTap(a);
        }
      });
      return;
    }
    ForEachLineChunk(layout, threads, [&](size_t base, size_t stride, size_t width) {
      for (long a = 0; a < n; a++)
      {
        float sum[kChunk];
        std::fill(sum, sum + width, 0.0f);
        for (long t = -r; t <= r; t++)
        {
          const long source = std::min(std::max(a + t, 0L), n - 1);
          const float w = kernel[t + r];
          const float* line = in + base + source * stride;
          for (size_t c = 0; c < width; c++)
          {
            sum[c] += w * line[c];
          }
        }
        std::copy(sum, sum + width, out + base + a * stride);
      }
    });
  }
}
