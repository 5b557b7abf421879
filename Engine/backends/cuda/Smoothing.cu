// The separable Gaussian of the field, one axis per launch for all three components, clamped
// borders, the weights of GaussianKernel.h in a small device buffer of the back end (every
// thread of a warp reads the same tap, served from L1; per back end, so concurrent
// registrations cannot mix weights).
#include "KernelCommon.cuh"

namespace disc
{
  namespace cuda
  {
    namespace
    {
      // Each thread writes `Outputs` consecutive voxels along the axis of every component from
      // one window of taps + Outputs - 1 samples; every output still sums its taps in the
      // CPU's order. The three components' loads are independent and in flight together.
      template <int Axis, int Outputs>
      __global__ void ConvolveKernel(FieldPair field, Extent e,
                                     const float* __restrict__ weights, int taps,
                                     const int* halt)
      {
        int position[3] = {static_cast<int>(blockIdx.x * blockDim.x + threadIdx.x),
                           static_cast<int>(blockIdx.y * blockDim.y + threadIdx.y),
                           static_cast<int>(blockIdx.z * blockDim.z + threadIdx.z)};
        position[Axis] *= Outputs;
        if (position[0] >= e.nx || position[1] >= e.ny || position[2] >= e.nz || Halted(halt))
        {
          return;
        }
        const int r = taps / 2;
        const int first = position[Axis];
        const int length = Axis == 0 ? e.nx : (Axis == 1 ? e.ny : e.nz);
        const size_t stride = Axis == 0 ? 1 : (Axis == 1 ? static_cast<size_t>(e.nx)
                                                         : static_cast<size_t>(e.nx) * e.ny);
        const size_t v =
          (static_cast<size_t>(position[2]) * e.ny + position[1]) * e.nx + position[0];
        const size_t lineStart = v - first * stride;
        float sum[3][Outputs];
#pragma unroll
        for (int c = 0; c < 3; c++)
        {
#pragma unroll
          for (int o = 0; o < Outputs; o++)
          {
            sum[c][o] = 0;
          }
        }
        for (int t = 0; t < taps + Outputs - 1; t++)
        {
          const size_t sample = lineStart + min(max(first - r + t, 0), length - 1) * stride;
          float value[3];
#pragma unroll
          for (int c = 0; c < 3; c++)
          {
            value[c] = __ldg(field.in[c] + sample);
          }
#pragma unroll
          for (int o = 0; o < Outputs; o++)
          {
            const int tap = t - o;
            if (tap >= 0 && tap < taps)
            {
              const float w = weights[tap];
#pragma unroll
              for (int c = 0; c < 3; c++)
              {
                sum[c][o] += w * value[c];
              }
            }
          }
        }
#pragma unroll
        for (int o = 0; o < Outputs; o++)
        {
          if (first + o < length)
          {
#pragma unroll
            for (int c = 0; c < 3; c++)
            {
              field.out[c][v + o * stride] = sum[c][o];
            }
          }
        }
      }

      template <int Axis, int Outputs>
      void Convolve(FieldPair field, const Extent& e, const float* weights, int taps,
                    const int* halt, cudaStream_t stream)
      {
        Extent threads = e;
        int* along = Axis == 0 ? &threads.nx : (Axis == 1 ? &threads.ny : &threads.nz);
        *along = (*along + Outputs - 1) / Outputs;
        ConvolveKernel<Axis, Outputs>
          <<<VolumeGrid(threads), VolumeBlock(), 0, stream>>>(field, e, weights, taps, halt);
      }
    }

    void LaunchConvolve(FieldPair field, Extent extent, int axis, const float* weights,
                        int taps, const int* halt, cudaStream_t stream)
    {
      // A thread takes several outputs, so each sample is loaded once per group of outputs
      // instead of once per output: two along x (one output per thread had the x pass at 0.72
      // against 0.48 ms at 512x512x136 on an H100, four was no faster), four along y and z
      // (eight was no faster along z and slower along y).
      switch (axis)
      {
        case 0:
          Convolve<0, 2>(field, extent, weights, taps, halt, stream);
          break;
        case 1:
          Convolve<1, 4>(field, extent, weights, taps, halt, stream);
          break;
        default:
          Convolve<2, 4>(field, extent, weights, taps, halt, stream);
          break;
      }
      CheckLaunch("ConvolveKernel");
    }
  }
}
