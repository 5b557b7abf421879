// The start and the end of an iteration in a batch: its sums cleared, then recorded for the
// host and the stopping rule of StoppingRule.h evaluated on the device, so the host reads a
// whole batch with one wait.
#include "../../StoppingRule.h"
#include "KernelCommon.cuh"

namespace disc
{
  namespace cuda
  {
    namespace
    {
      __global__ void ClearIterationKernel(double* sums, int count, FillProgress* fill,
                                           const int* halt)
      {
        if (Halted(halt))
        {
          return;
        }
        for (int i = threadIdx.x; i < count; i += blockDim.x)
        {
          sums[i] = 0;
        }
        if (threadIdx.x == 0)
        {
          *fill = FillProgress{};
        }
      }

      __global__ void FinishIterationKernel(const double* sums, const FillProgress* fill,
                                            int window, double epsilon, double relative,
                                            double* history,
                                            IterationSums* records, int* ran, int* halt)
      {
        if (Halted(halt))
        {
          return;
        }
        const int index = *ran;
        IterationSums& record = records[index];
        record.sumUpdate = sums[Sum_Update];
        record.sumField = sums[Sum_Field];
        record.sumA = sums[Sum_A];
        record.sumB = sums[Sum_B];
        record.masked = static_cast<double>(fill->masked);
        record.unfilled = static_cast<double>(fill->unfilled);
        record.fillPasses = fill->passes;
        *ran = index + 1;
        const double l = RelativeUpdate(record.sumUpdate, record.sumField);
        history[window + index] = l;
        if (StopRuleFires(history[index], l, epsilon, relative))
        {
          *halt = 1;
        }
      }
    }

    void LaunchClearIteration(double* sums, int count, FillProgress* fill, const int* halt,
                              cudaStream_t stream)
    {
      ClearIterationKernel<<<1, 32, 0, stream>>>(sums, count, fill, halt);
      CheckLaunch("ClearIterationKernel");
    }

    void LaunchFinishIteration(const double* sums, const FillProgress* fill, int window,
                               double epsilon, double relative, double* history,
                               IterationSums* records, int* ran, int* halt, cudaStream_t stream)
    {
      FinishIterationKernel<<<1, 1, 0, stream>>>(sums, fill, window, epsilon, relative, history,
                                                 records, ran, halt);
      CheckLaunch("FinishIterationKernel");
    }
  }
}
