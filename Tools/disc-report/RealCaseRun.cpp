#include "RealCaseRun.h"

#include "CannyEdges.h"
#include "RegisterCase.h"
#include "DicomFiles.h"
#include "Exception.h"
#include "InPlaneBlocks.h"
#include "ItkImageIo.h"
#include "OverlapMetrics.h"
#include "Pictures.h"
#include "PngWriter.h"
#include "Resample.h"
#include "RtStructReader.h"
#include "contours/ContourRasterizer.h"
#include "contours/StructurePropagation.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace disc
{
  namespace
  {
    namespace fs = std::filesystem;

    StructureSet ReadOnlyRtStruct(const fs::path& folder)
    {
      std::vector<std::string> files = ListDicomFiles(folder.string());
      if (files.size() != 1)
      {
        throw Exception(ErrorKind::BadInput, folder.string() + ": expected one RTSTRUCT file");
      }
      return ReadRtStruct(ReadFileBytes(files[0]));
    }

    Mask And(const Mask& a, const Mask& b)
    {
      Mask out(a.geometry, 0);
      for (size_t v = 0; v < out.voxels.size(); v++)
      {
        out.voxels[v] = a.voxels[v] && b.voxels[v];
      }
      return out;
    }

    size_t Count(const Mask& m)
    {
      size_t n = 0;
      for (auto v : m.voxels)
      {
        n += v != 0;
      }
      return n;
    }

    // The slice with the most valid voxels: the middle of the evaluable slab.
    int ValidSlice(const Mask& valid)
    {
      const Geometry& g = valid.geometry;
      const size_t slice = static_cast<size_t>(g.size[0]) * g.size[1];
      int best = 0;
      size_t bestCount = 0;
      for (int k = 0; k < g.size[2]; k++)
      {
        size_t n = std::count(valid.voxels.begin() + k * slice, valid.voxels.begin() + (k + 1) * slice, 1);
        if (n > bestCount)
        {
          best = k;
          bestCount = n;
        }
      }
      return best;
    }
  }

  std::string OrganKey(const std::string& roiName)
  {
    std::string key = roiName;
    std::transform(key.begin(), key.end(), key.begin(), [](unsigned char c) { return std::tolower(c); });
    for (const std::string suffix : {"_planct", "_cbct"})
    {
      if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0)
      {
        key.erase(key.size() - suffix.size());
      }
    }
    return key;
  }

  RealCaseOutcome RunRealCase(const ReportOptions& options, const std::string& folder, const std::string& reportFolder,
                              const LogSink& log)
  {
    RealCaseOutcome outcome;
    outcome.folder = folder;
    const fs::path root(folder);
    log(LogLevel::Info, "real case: reading " + folder);
    const Image ct = ReadImage((root / "planning-ct").string());
    const Image cbct = options.realShrink > 1
                         ? InPlaneBlockMeans(ReadImage((root / "cbct-cb07").string()), options.realShrink,
                                             static_cast<float>(options.caseOptions.paddingValue))
                         : ReadImage((root / "cbct-cb07").string());
    const StructureSet ctStructures = ReadOnlyRtStruct(root / "rtstruct-planning-ct");
    const StructureSet cbctStructures = ReadOnlyRtStruct(root / "rtstruct-cbct-cb07");

    std::vector<CaseResult> results;
    for (Mode mode : {Mode::Disc, Mode::Demons})
    {
      RegistrationParams params = options.params;
      params.mode = mode;
      const std::string name = mode == Mode::Disc ? "DISC" : "demons";
      log(LogLevel::Info, "real case: registering with " + name);
      CaseInput input;
      input.ct = &ct;
      input.cbct = &cbct;
      input.ctStructures = &ctStructures.structures;
      input.params = params;
      input.outputs.warped = false;
      input.outputs.maps = false;
      results.push_back(RegisterCase(input, RunContext()));
      const CaseResult& r = results.back();
      outcome.runs.push_back(SummariseRun(name, r));
    }
    const CaseResult& disc = results[0];
    const CaseResult& demons = results[1];
    const Mask& valid = disc.valid;
    outcome.validShare = static_cast<double>(Count(valid)) / valid.voxels.size();

    // The structures as the product propagates them (RegisterCase: rasterise on the CT, pull
    // through R(x + u(x)), re-contour on the CBCT), and through the rigid stage alone; then the
    // propagated and the expert contours filled on the CBCT grid.
    const Geometry& grid = cbct.geometry;
    const DisplacementField zero(grid);
    for (const auto& expert : cbctStructures.structures)
    {
      for (size_t n = 0; n < ctStructures.structures.size(); n++)
      {
        const Structure& planned = ctStructures.structures[n];
        if (OrganKey(planned.name) != OrganKey(expert.name))
        {
          continue;
        }
        RealStructureScores s;
        s.ctName = planned.name;
        s.cbctName = expert.name;
        const Mask reference = And(RasterizeContours(expert.contours, grid), valid);
        const Structure propagated[4] = {PropagateStructure(planned, ct.geometry, zero, RigidTransform()),
                                         PropagateStructure(planned, ct.geometry, zero, disc.rigid.transform),
                                         demons.structures[n], disc.structures[n]};
        for (int m = 0; m < 4; m++)
        {
          const Mask estimate = And(RasterizeContours(propagated[m].contours, grid), valid);
          s.dice[m] = Dice(estimate, reference);
          s.hd95[m] = Hausdorff95(estimate, reference);
        }
        outcome.structures.push_back(s);
      }
    }

    log(LogLevel::Info, "real case: image metrics");
    const RigidTransform& rigid = disc.rigid.transform;
    const Image ctOriginal = ResampleImage(ct, grid, [&](const Vec3& x) { return rigid.Apply(x); }, -1000, options.threads);
    const std::vector<ImagePair> pairs = {{"CT_original-CBCT_original", &ctOriginal, &cbct},
                                          {"CT_demons-CBCT_original", &demons.deformedCt, &cbct},
                                          {"CT_DISC-CBCT_original", &disc.deformedCt, &cbct},
                                          {"CT_DISC-CBCT_corrected", &disc.deformedCt, &disc.registration.correctedFixed}};
    EdgeMetric edges = [](const Image& a, const Image& b, const Mask& region) { return EdgeRmse(a, b, region); };
    outcome.pairs = ScorePairs(pairs, valid, edges, PairSettings(), options.threads);

    const int k = ValidSlice(valid);
    fs::create_directories(fs::path(reportFolder) / "real");
    auto save = [&](const std::string& name, const Picture& p, const std::string& caption) {
      WritePng((fs::path(reportFolder) / "real" / name).string(), p.width, p.height, 3, p.rgb);
      outcome.figures.push_back({"real/" + name, caption});
    };
    save("images.png",
         SideBySide({GreySlice(ctOriginal, k, -300, 400), GreySlice(cbct, k, -300, 400),
                     GreySlice(disc.registration.correctedFixed, k, -300, 400)}),
         "Real case, transverse slice " + std::to_string(k) + " (-300..400 HU): CT after rigid alignment | CBCT | "
         "CBCT corrected by DISC.");
    save("checkerboards.png",
         SideBySide({Checkerboard(ctOriginal, cbct, k, -300, 400, 32), Checkerboard(demons.deformedCt, cbct, k, -300, 400, 32),
                     Checkerboard(disc.deformedCt, disc.registration.correctedFixed, k, -300, 400, 32)}),
         "Real case checkerboards (32-voxel tiles): CT_original / CBCT_original | CT_demons / CBCT_original | "
         "CT_DISC / CBCT_corrected.");
    save("differences.png",
         SideBySide({DifferenceSlice(ctOriginal, cbct, valid, k, 500), DifferenceSlice(demons.deformedCt, cbct, valid, k, 500),
                     DifferenceSlice(disc.deformedCt, disc.registration.correctedFixed, valid, k, 500)}),
         "Real case differences -500..500 HU (grey where CT and CBCT do not both have data): CT_original - "
         "CBCT_original | CT_demons - CBCT_original | CT_DISC - CBCT_corrected.");
    save("histograms.png",
         Histograms({{&cbct, {{220, 0, 0}}}, {&disc.registration.correctedFixed, {{0, 90, 255}}},
                     {&disc.deformedCt, {{0, 170, 0}}}},
                    valid, -1000, 1500, 125, 500, 200),
         "Real case HU histograms where both images have data, -1000..1500 HU: CBCT original (red), CBCT "
         "corrected by DISC (blue), CT_DISC (green).");
    return outcome;
  }
}
