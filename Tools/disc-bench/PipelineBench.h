#pragma once
// disc-bench --pipeline, on the test bed's synthetic cases (CBCT at paper size, CT at
// 512x512x80 over the paper CT's extent, CPU back end):
// - the rigid stage, the pyramid and the previous full-resolution ITK stage, on the mask the
//   pipeline gives it, each timed (wall and process CPU seconds) and scored against the best
//   rigid fit to the case's truth (the truth holds deformation too, so no rigid result is exact);
// - with `deformable`, the whole use case (RegisterCase) once per case, each stage timed.
#include "JsonWriter.h"

#include <array>

namespace disc
{
  namespace bench
  {
    struct PipelineOptions
    {
      int seeds = 3;
      std::array<int, 3> ctSize{{512, 512, 80}};
      bool deformable = false;
      int threads = 0;
    };

    void RunPipelineBench(const PipelineOptions& options, JsonWriter& json);
  }
}
