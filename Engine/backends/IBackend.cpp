#include "IBackend.h"

namespace disc
{
  std::vector<IterationStats> IBackend::RunIterations(const IterationSettings& settings, int,
                                                      const std::vector<double>&)
  {
    WarpMoving();
    if (settings.correct)
    {
      CorrectIntensity(settings.correction);
    }
    UpdateField(settings.force, settings.correct, settings.minDifference);
    SmoothField(settings.smoothingSigma);
    return {ReadStats()};
  }
}
