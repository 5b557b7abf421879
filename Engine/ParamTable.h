#pragma once
// The one table of registration parameters: every key with its CLI option, help text and valid
// range, in the order the README lists them. The JSON reader and writer (orthanc.json, REST,
// job content, summary.json), RegistrationParams::Validate, disc-register's options and the
// README's table are all walks over VisitParameters, so a parameter is added in one place.
// Defaults are the values of a default-constructed RegistrationParams.
#include "Params.h"

#include <limits>
#include <string>

namespace disc
{
  struct ParamKey
  {
    const char* key;      // JSON key; "Rigid.Levels" lives in the "Rigid" object
    const char* option;   // disc-register option; for a bool, a flag that turns it off
    const char* value;    // the option's value placeholder (nullptr for a flag)
    const char* help;
    const char* autoMeaning = nullptr;  // nullable numbers: what null (unset) means
    bool inConfiguration = true;        // false: REST and CLI only (Device is top-level in orthanc.json)
  };

  // Valid values of a number (and of each component of a radius).
  struct Range
  {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool minExclusive = false;

    static Range Between(double low, double high) { return {low, high, false}; }
    static Range AtLeast(double low) { return {low, std::numeric_limits<double>::infinity(), false}; }
    static Range Above(double low) { return {low, std::numeric_limits<double>::infinity(), true}; }
    static Range Any() { return {}; }

    bool Contains(double value) const;
    // "must be between 1 and 6", "must be > 0", ... (integers and reals worded apart).
    std::string Requirement(bool integer) const;
  };

  // Calls visit(key, field, range) for each parameter of `params` (const or not); enum, bool
  // and radius fields come with Range::Any() or their components' range.
  template <typename Params, typename Visitor>
  void VisitParameters(Params& p, Visitor&& visit)
  {
    visit(ParamKey{"Mode", "--mode", "disc|demons", "`disc` or `demons` (the same pipeline without correction)"},
          p.mode, Range::Any());
    visit(ParamKey{"Force", "--force", "double|passive|active", "`double`, `passive` (∇I_s only) or `active` (∇I_m only)"},
          p.force, Range::Any());
    visit(ParamKey{"Device", "--device", "auto|cpu|cuda",
                   "`auto` (CUDA if usable, else CPU, reason logged; a CUDA failure during the run falls back to "
                   "the CPU), `cuda`, `cpu`; in orthanc.json the top-level `Device`",
                   nullptr, false},
          p.device, Range::Any());
    visit(ParamKey{"Levels", "--levels", "N", "pyramid levels, each halving the grid"}, p.levels, Range::Between(1, 6));
    visit(ParamKey{"MaxIterationsPerLevel", "--max-iterations", "N", "cap per level"}, p.maxIterationsPerLevel,
          Range::Between(1, 100000));
    visit(ParamKey{"StopEpsilon", "--stop-epsilon", "E", "stop a level when l(k−window) − l(k) ≤ E"}, p.stopEpsilon,
          Range::AtLeast(0));
    visit(ParamKey{"StopWindow", "--stop-window", "N", "window of the stopping rule"}, p.stopWindow,
          Range::Between(1, 1000));
    visit(ParamKey{"StopRelative", "--stop-relative", "F",
                   "also stop when l(k−window) − l(k) ≤ F·l(k−window): the field grew by less than F over the window"},
          p.stopRelative, Range::Between(0, 1));
    visit(ParamKey{"FullLevelStopWindow", "--full-level-stop-window", "N",
                   "the stopping window on the full-resolution level is at least N (0: StopWindow)"},
          p.fullLevelStopWindow, Range::Between(0, 1000));
    visit(ParamKey{"SmoothingSigma", "--sigma", "S",
                   "Gaussian of the field, voxels of the level (1.5 folded fields on simulated CBCTs)"},
          p.smoothingSigma, Range::Between(0, 10));
    visit(ParamKey{"IntensityDifferenceThreshold", "--diff-threshold", "HU",
                   "no force where |I_m − I_s| is below it, HU (flat regions would drift)"},
          p.intensityDifferenceThreshold, Range::AtLeast(0));
    visit(ParamKey{"GlobalShift", "--no-global-shift", nullptr, "the ΔHU mean match of the CBCT to the CT"},
          p.globalShift, Range::Any());
    visit(ParamKey{"PatchRadius", "--patch-radius", "R|RX,RY,RZ", "half-size of the a,b patch (1,1,1: 3x3x3)"},
          p.patchRadius, Range::Between(1, 5));
    visit(ParamKey{"FillRadius", "--fill-radius", "R|RX,RY,RZ", "half-size of the fill neighbourhood (3,3,1: 7x7x3)"},
          p.fillRadius, Range::Between(1, 10));
    visit(ParamKey{"FillH", "--fill-h", "HU", "h of the fill weights w = exp(−(ΔI_s)²/h²), HU"}, p.fillH, Range::Above(0));
    visit(ParamKey{"HU0", "--hu0", "HU", "mask threshold on |I_m − I_s|, HU", "max(2·|ΔHU|, HU0Floor)"}, p.hu0,
          Range::Above(0));
    visit(ParamKey{"HU0Floor", "--hu0-floor", "HU", "lowest derived HU0, HU"}, p.hu0Floor, Range::AtLeast(0));
    visit(ParamKey{"AMin", "--a-min", "A", "lowest accepted a", "AMinFactor × median(a)"}, p.aMin, Range::Above(0));
    visit(ParamKey{"AMax", "--a-max", "A", "highest accepted a", "AMaxFactor × median(a)"}, p.aMax, Range::Above(0));
    visit(ParamKey{"AMinFactor", "--a-min-factor", "F", "a_min / median(a)"}, p.aMinFactor, Range::Above(0));
    visit(ParamKey{"AMaxFactor", "--a-max-factor", "F", "a_max / median(a)"}, p.aMaxFactor, Range::Above(0));
    visit(ParamKey{"CbctPaddingValue", "--cbct-padding", "V", "CBCT value marking voxels outside its field of view",
                   "the volume's minimum"},
          p.cbctPaddingValue, Range::Any());
    visit(ParamKey{"CtBlurSigma", "--ct-blur", "MM",
                   "Gaussian sigma of the CT before the forces and the correction, mm, to meet the CBCT's "
                   "resolution (0: the CT as it is)"},
          p.ctBlurMm, Range::Between(0, 10));
    visit(ParamKey{"ShadingSigma", "--shading-sigma", "MM",
                   "Gaussian sigma of the CBCT shading flattened before the deformable stage, mm (0: the global "
                   "shift alone)"},
          p.shadingSigmaMm, Range::Between(0, 500));
    visit(ParamKey{"FovMargin", "--fov-margin", "MM",
                   "band inside the edge of the CBCT's field of view (and of the CT's coverage) without force or "
                   "correction, mm (0: force up to the edge)"},
          p.fovMarginMm, Range::Between(0, 100));
    visit(ParamKey{"Rigid.Enabled", "--no-rigid", nullptr, "rigid pre-alignment (VersorRigid3D, Mattes MI, multi-level)"},
          p.rigid.enabled, Range::Any());
    visit(ParamKey{"Rigid.Levels", "--rigid-levels", "N", "rigid resolution levels"}, p.rigid.levels,
          Range::Between(1, 5));
    visit(ParamKey{"Rigid.IterationsPerLevel", "--rigid-iterations", "N", "rigid iterations per level"},
          p.rigid.iterationsPerLevel, Range::Between(1, 100000));
    visit(ParamKey{"Rigid.SamplingFraction", "--rigid-sampling", "F",
                   "without the pyramid: share of voxels the rigid metric samples"},
          p.rigid.samplingFraction, Range{0, 1, true});
    visit(ParamKey{"Rigid.HistogramBins", "--rigid-bins", "N", "Mattes MI histogram bins"}, p.rigid.histogramBins,
          Range::Between(8, 512));
    visit(ParamKey{"Rigid.Pyramid", "--no-rigid-pyramid", nullptr,
                   "rigid levels on block-averaged images with a fixed sample budget; off: ITK's multi-resolution "
                   "method on the full-resolution images (the stage before #15, several times slower)"},
          p.rigid.pyramid, Range::Any());
    visit(ParamKey{"Rigid.FinestSpacingMm", "--rigid-spacing", "MM",
                   "pyramid: voxel spacing of the finest rigid level, mm"},
          p.rigid.finestSpacingMm, Range::Between(0.25, 20));
    visit(ParamKey{"Rigid.SamplesPerLevel", "--rigid-samples", "N",
                   "pyramid: CBCT samples the metric reads per level"},
          p.rigid.samplesPerLevel, Range::Between(1000, 10000000));
    visit(ParamKey{"Rigid.KeepDelivered", "--no-keep-delivered", nullptr,
                   "in a shared frame, keep the delivered alignment unless the rigid result matches the soft "
                   "tissue clearly better (Rigid.SoftTissueGain)"},
          p.rigid.keepDelivered, Range::Any());
    visit(ParamKey{"Rigid.SoftTissueGain", "--soft-tissue-gain", "F",
                   "share by which the rigid result's soft-tissue match must beat the delivered alignment's"},
          p.rigid.softTissueGain, Range::AtLeast(0));
    visit(ParamKey{"Plausibility.MaxRigidCorrection", "--max-rigid-correction", "MM",
                   "refuse a rigid result that moves the CBCT's field-of-view centre farther from where the "
                   "coordinates put it (the shared frame, or on the CT's centre when frames are far apart), mm"},
          p.plausibility.maxRigidCorrectionMm, Range::Above(0));
    visit(ParamKey{"Plausibility.MinimumOverlap", "--min-overlap", "F",
                   "refuse a pair where the rigidly placed CT covers less of the CBCT's field of view"},
          p.plausibility.minimumOverlap, Range::Between(0, 1));
  }

  // The choice fields from their names (ToString's); throw Exception(BadParameter) otherwise.
  inline void ParseInto(const std::string& text, Mode& value) { value = ParseMode(text); }
  inline void ParseInto(const std::string& text, ForceType& value) { value = ParseForceType(text); }
  inline void ParseInto(const std::string& text, DeviceChoice& value) { value = ParseDeviceChoice(text); }

  // The README's parameter table (Markdown), from the table above and the defaults.
  std::string ParametersMarkdownTable();

  // The value of `key` as the README and the help text show it: "2", "0.0001", "1,1,1", "on",
  // "disc"; a nullable number left unset shows what null means. Throws Internal for unknown keys.
  std::string ValueText(const RegistrationParams& params, const std::string& key);
}
