#include "ArtefactFreeRun.h"

#include "FieldOnlyRun.h"

#include <algorithm>

namespace disc
{
  namespace
  {
    // The primary inside the CBCT's field of view and a value below every intensity outside it.
    // The primary's air is exactly the case's padding value (-1000 HU): with that padding the
    // pipeline would take the air around the body for outside the field of view and keep the
    // force FovMargin away from the skin. The run then sees the CBCT's field of view only.
    Image PrimaryInFieldOfView(const SyntheticCase& c, float& padding)
    {
      Image primary = c.cbctPrimary;
      const float lowest = *std::min_element(primary.voxels.begin(), primary.voxels.end());
      padding = std::min(lowest, -1000.0f) - 2000.0f;
      for (size_t v = 0; v < primary.voxels.size(); v++)
      {
        if (!c.cbctFov.voxels[v])
        {
          primary.voxels[v] = padding;
        }
      }
      return primary;
    }
  }

  std::vector<ArtefactFreeOutcome> RunArtefactFree(const ReportOptions& options, const SyntheticCase& c,
                                                   const std::string& tag, const LogSink& log)
  {
    std::vector<ArtefactFreeOutcome> outcomes;
    const Mask body = StructureMask(c.cbctLabels, Label_Body);
    float padding = 0;
    const Image primary = PrimaryInFieldOfView(c, padding);
    for (Mode mode : {Mode::Disc, Mode::Demons})
    {
      ArtefactFreeOutcome o;
      o.method = MethodName(mode);
      log(LogLevel::Info, tag + ": " + o.method + ", the CT to the artefact-free primary");
      const CaseResult r = RegisterFieldOnly(options, mode, c.ct, primary, padding);
      o.seconds = r.totalSeconds;
      o.error = FieldError(r.CompositeField(), c.truth, body);
      outcomes.push_back(o);
    }
    return outcomes;
  }
}
