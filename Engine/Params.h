#pragma once
// Every tunable of a registration, with its default. The one source of truth: the CLI and
// the Orthanc plugin's configuration fill this struct; nothing else holds a parameter.
#include <array>
#include <cmath>
#include <string>

namespace disc
{
  enum class Mode
  {
    Disc,    // demons with the CBCT intensity correction (the method)
    Demons   // plain double-force demons: the same pipeline with the correction off
  };

  enum class ForceType
  {
    Double,   // both gradients (eq. 1)
    Passive,  // gradient of the static (CBCT) image only: Thirion's original demons
    Active    // gradient of the deformed moving (CT) image only
  };

  enum class DeviceChoice
  {
    Auto,  // CUDA when a usable device is present, else CPU (the reason is logged)
    Cpu,
    Cuda
  };

  struct RigidParams
  {
    bool enabled = true;           // rigid pre-alignment before DIR (ITK, Mattes MI)
    int levels = 3;                // pyramid: spacings 4x, 2x, 1x finestSpacingMm; full resolution: shrink 4, 2, 1
    int iterationsPerLevel = 200;  // the cap of each level
    int histogramBins = 50;
    // The default method runs every level on block-averaged copies of both images with a fixed
    // sample budget; pyramid = false restores the previous stage (ITK's schedule on the
    // full-resolution images, samplingFraction of their voxels, a line-search descent).
    bool pyramid = true;
    double finestSpacingMm = 2.0;  // pyramid: spacing of the finest level
    int samplesPerLevel = 10000;   // pyramid: fixed-image samples per level
    double samplingFraction = 0.05;  // full resolution: share of the voxels sampled
    // In a shared frame, the result is discarded for the alignment the CBCT arrived with unless
    // it matches the soft tissue better by more than the share softTissueGain
    // (SoftTissueMatch.h): the rigid metric is led by bone, and organs that slid against it
    // stay where the delivered set-up put them. The set-up that was treated is the prior a
    // correction has to beat clearly.
    bool keepDelivered = true;
    double softTissueGain = 0.1;
  };

  // Refusals of implausible pairs and results: a clear failure before anything is written.
  struct PlausibilityParams
  {
    // The rigid stage may move the centre of the CBCT's field of view at most this far (mm) from
    // where the coordinates put it: the shared frame, or the CT's grid centre when the frames
    // are far apart, whichever is nearer (RigidPlausibility.h). Set-up corrections are
    // millimetres to a few centimetres; beyond this the images are not of the same anatomy or
    // the stage failed.
    double maxRigidCorrectionMm = 100.0;
    // Share of the CBCT's field of view that the rigidly placed CT must cover: below it the
    // deformable stage would register a small part of the CBCT and the rest would be unknown.
    double minimumOverlap = 0.5;
  };

  struct RegistrationParams
  {
    Mode mode = Mode::Disc;
    ForceType force = ForceType::Double;
    DeviceChoice device = DeviceChoice::Auto;

    // Multi-resolution: level L-1 is the coarsest (each level halves the grid), level 0 full.
    int levels = 2;
    int maxIterationsPerLevel = 300;

    // Stopping rule: stop a level at iteration k when l(k - window) - l(k) <= epsilon, with
    // l(k) = sum|dr(k+1)| / sum|r(k)| (update over field magnitude, summed over valid voxels).
    double stopEpsilon = 1e-4;
    int stopWindow = 10;
    // Beyond the paper: also stop when l fell by less than this share of l(k - window) over the
    // window (StoppingRule.h). 0 = the published rule alone. 0.2: with the published rule alone
    // the coarse level ran its 300-iteration cap on every test-bed case while the field slid,
    // and stopping it after 22-25 iterations lowered the error on each of them
    // (TestBed/results/2026-12-18-stopping).
    double stopRelative = 0.2;
    // Beyond the paper: the window on the full-resolution level is at least this (0: StopWindow
    // there too). l rises there after the upsampling, so the rule fires at its first chance and
    // the full level ran StopWindow + 1 iterations whatever the images; 20 (21 iterations, the
    // coarse level unchanged) lowered the field error and the truth = identity motion on every
    // paper-size test-bed case (TestBed/results/2026-12-22-full-level).
    int fullLevelStopWindow = 20;

    // Gaussian regularisation of the field after each update, sigma in voxels of the level.
    // 3 rather than 1.5: on paper-size physics-simulated CBCTs 1.5 folded the field (min det J
    // -0.9, mean error 6.3 mm) where 3 did not (0.41, 2.8 mm).
    double smoothingSigma = 3.0;

    // No demons force where |I_m - I_s| is below this (HU): keeps noise in flat regions from
    // moving the field (ITK's IntensityDifferenceThreshold, in HU).
    double intensityDifferenceThreshold = 1.0;

    // Global mean match of the CBCT to the CT before DIR (dHU = mean(CT) - mean(CBCT)).
    bool globalShift = true;

    // Intensity correction (DISC only). Half-sizes of the boxes along x, y, z.
    std::array<int, 3> patchRadius{{1, 1, 1}};  // 3x3x3 patch for a and b
    std::array<int, 3> fillRadius{{3, 3, 1}};   // 7x7x3 neighbourhood T of the weighted fill
    double fillH = 50.0;                        // h of w = exp(-(Is(i)-Is(x))^2 / h^2), HU

    // Mask thresholds. NaN = derive: HU0 = max(2|dHU|, hu0Floor), a_min/a_max =
    // aMinFactor/aMaxFactor x median(a) measured before DIR.
    double hu0 = NAN;
    double hu0Floor = 100.0;  // keeps HU0 usable when the CBCT has little global offset
    double aMin = NAN;
    double aMax = NAN;
    // 0.1 / 2 rather than the published 0.5 / 1.5: a low a is a flat CT patch under CBCT noise,
    // whose correction flattens the noise rather than inventing structure, and the published
    // range masked 80% of the valid voxels on the physics phantoms for that reason alone. Lower
    // field error and identity drift on every paper-size case measured; an a_max of 3-4 helped
    // the real-CT anatomies further but not the phantoms (TestBed/results/2026-12-22-a-range).
    double aMinFactor = 0.1;
    double aMaxFactor = 2.0;

    // CBCT voxels equal to the padding value, connected to the slice border, are outside the
    // reconstructed field of view. NaN = the volume's minimum.
    double cbctPaddingValue = NAN;

    // Gaussian sigma (mm) of the CT as the forces and the correction see it
    // (pipeline/ResolutionMatch.h): the planning CT is sharper than an FDK CBCT. 0 = off.
    double ctBlurMm = 0.0;

    // Gaussian sigma (mm) of the CBCT shading that is flattened before the deformable stage
    // (pipeline/ShadingFlattening.h): the smooth part of CT - CBCT over soft tissue, around its
    // mean, so dHU and HU0 stay as published. 0 = off (the global shift alone).
    double shadingSigmaMm = 0.0;

    // Band (mm, in-plane and along the slices) inside the edge of the valid region where the
    // deformable stage has no force and no correction: truncation bands and shading at a
    // CBCT's field-of-view edge push the field one way where the body crosses the edge and
    // the field slides as a whole (pipeline/RegisterCase.cpp). 0 = the whole valid region.
    // 10: on a real pelvic CT as the anatomy the field drifted to 28 mm mean error without it
    // (small case) and stays at 2 mm with it; better on every case measured
    // (TestBed/results/2026-12-18-fov-margin).
    double fovMarginMm = 10.0;

    RigidParams rigid;
    PlausibilityParams plausibility;

    // Throws disc::Exception(BadParameter) naming the first parameter out of range.
    void Validate() const;

    // The stopping rule's window on `level` (0: full resolution).
    int StopWindowOfLevel(int level) const;
  };

  // The method as published and as first implemented here: field smoothing 1.5 voxels, a force
  // at every intensity difference, HU0 = 2|dHU| with no floor, a in [0.5, 1.5] x median(a),
  // the CT at its own resolution,
  // the force up to the field of view's edge, the published stopping rule alone.
  // The defaults differ where measurement on simulated CBCTs said so (TestBed/results/).
  RegistrationParams PaperParams();

  const char* ToString(Mode mode);
  const char* ToString(ForceType force);
  const char* ToString(DeviceChoice device);
  // Parse the names ToString gives; throw disc::Exception(BadParameter) otherwise.
  Mode ParseMode(const std::string& text);
  ForceType ParseForceType(const std::string& text);
  DeviceChoice ParseDeviceChoice(const std::string& text);
}
