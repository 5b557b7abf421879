#pragma once
// Where the time outside the levels goes on the CUDA back end: each step the driver runs
// before the first level and after the last one (and, between them, 32 iterations and a
// pause standing for the levels), called on the back end directly and timed on the host, and
// one image's way to the host (the zero-filled std::vector it lands in, then a
// pageable cudaMemcpy or the back end's staged copy into it).
#include "BenchCase.h"

#include <string>
#include <vector>

namespace disc
{
  namespace bench
  {
    struct StepTiming
    {
      std::string name;
      double ms = 0;  // median over the repetitions, a fresh back end each
    };

    std::vector<StepTiming> TimeOutsideLevels(const BenchCase& c, int repeat);
  }
}
