#include "IBackend.h"

namespace disc
{
  void IBackend::RunSteps(const IterationSettings& settings)
  {
    WarpMoving();
    if (settings.correct)
    {
      CorrectIntensity(settings.correction);
    }
    UpdateField(settings.force, settings.correct, settings.minDifference);
    SmoothField(settings.smoothingSigma);
  }

  std::vector<IterationStats> IBackend::RunIterations(const IterationSettings& settings, int,
                                                      const std::vector<double>&)
  {
    RunSteps(settings);
    return {ReadStats()};
  }
}
