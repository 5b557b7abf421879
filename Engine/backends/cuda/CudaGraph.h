#pragma once
// An instantiated CUDA graph captured from the work a function queues on a stream: replaying
// it launches that work in one call instead of one launch per kernel.
#include "CudaCheck.h"

#include <cuda_runtime_api.h>

#include <exception>
#include <functional>
#include <string>

namespace disc
{
  class CudaGraph
  {
  public:
    CudaGraph() = default;
    CudaGraph(const CudaGraph&) = delete;
    CudaGraph& operator=(const CudaGraph&) = delete;

    ~CudaGraph()
    {
      Reset();
    }

    bool Ready() const
    {
      return exec_ != nullptr;
    }

    void Reset() noexcept
    {
      if (exec_ != nullptr)
      {
        cudaGraphExecDestroy(exec_);
        exec_ = nullptr;
      }
    }

    // Captures what `enqueue` queues on `stream` (this thread's work only) without running
    // it. On failure the graph stays empty, the stream usable, and `reason` says why.
    bool Capture(cudaStream_t stream, const std::function<void()>& enqueue, std::string& reason)
    {
      Reset();
      CheckCuda(cudaStreamBeginCapture(stream, cudaStreamCaptureModeThreadLocal),
                "cudaStreamBeginCapture");
      reason.clear();
      try
      {
        enqueue();
      }
      catch (const std::exception& e)
      {
        reason = e.what();
      }
      cudaGraph_t graph = nullptr;
      const cudaError_t ended = cudaStreamEndCapture(stream, &graph);
      if (reason.empty() && ended != cudaSuccess)
      {
        reason = cudaGetErrorString(ended);
      }
      if (reason.empty())
      {
        const cudaError_t made = cudaGraphInstantiate(&exec_, graph, 0);
        if (made != cudaSuccess)
        {
          reason = cudaGetErrorString(made);
          exec_ = nullptr;
        }
      }
      if (graph != nullptr)
      {
        cudaGraphDestroy(graph);
      }
      cudaGetLastError();  // a failed capture leaves a sticky launch error behind
      return reason.empty();
    }

    void Launch(cudaStream_t stream) const
    {
      CheckCuda(cudaGraphLaunch(exec_, stream), "cudaGraphLaunch");
    }

  private:
    cudaGraphExec_t exec_ = nullptr;
  };
}
