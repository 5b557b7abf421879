#include "CaseRun.h"

#include "CannyEdges.h"
#include "CasePeers.h"
#include "FieldMetrics.h"
#include "FieldOnlyRun.h"
#include "Pictures.h"
#include "PngWriter.h"

#include <chrono>
#include <filesystem>

namespace disc
{
  namespace
  {
    namespace fs = std::filesystem;

    const double kLow = -300;   // soft-tissue window of the grey pictures, HU
    const double kHigh = 400;

    double SecondsSince(std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    int TumourSlice(const SyntheticCase& c)
    {
      const Geometry& g = c.cbctLabels.geometry;
      int best = g.size[2] / 2;
      size_t bestCount = 0;
      for (int k = 0; k < g.size[2]; k++)
      {
        size_t count = 0;
        for (int j = 0; j < g.size[1]; j++)
          for (int i = 0; i < g.size[0]; i++)
            count += c.cbctLabels.At(i, j, k) == Label_Tumour;
        if (count > bestCount)
        {
          bestCount = count;
          best = k;
        }
      }
      return best;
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
  }

  MethodRun SummariseRun(const std::string& name, const CaseResult& result)
  {
    MethodRun run;
    run.name = name;
    run.seconds = result.totalSeconds;
    run.deformableSeconds = result.registration.seconds;
    run.iterationsPerLevel = result.registration.iterationsPerLevel;
    run.backend = result.registration.backend;
    run.rigid = result.rigid;
    return run;
  }

  CaseOutcome RunCase(const ReportOptions& options, uint64_t seed, const std::string& reportFolder, const LogSink& log)
  {
    CaseOptions caseOptions = options.caseOptions;
    caseOptions.seed = seed;
    auto start = std::chrono::steady_clock::now();
    log(LogLevel::Info, "seed " + std::to_string(seed) + ": simulating the case");
    const SyntheticCase c = MakeSyntheticCase(caseOptions);
    const double simulateSeconds = SecondsSince(start);
    CaseOutcome outcome = RunCase(options, c, "seed-" + std::to_string(seed), reportFolder, log);
    outcome.simulateSeconds = simulateSeconds;
    outcome.source = "simulated head-and-neck phantom, seed " + std::to_string(seed);
    return outcome;
  }

  CaseOutcome RunCase(const ReportOptions& options, const SyntheticCase& c, const std::string& name,
                      const std::string& reportFolder, const LogSink& log)
  {
    CaseOutcome outcome;
    outcome.name = name;
    outcome.seed = c.options.seed;
    const std::string tag = name;

    std::vector<MethodResult> results;
    for (Mode mode : {Mode::Disc, Mode::Demons})
    {
      RegistrationParams params = options.params;
      params.mode = mode;
      const std::string name = MethodName(mode);
      log(LogLevel::Info, tag + ": registering with " + name);
      const RunContext context(
        [&](LogLevel level, const std::string& m) {
          if (level != LogLevel::Info)
          {
            log(level, tag + " " + name + ": " + m);
          }
        },
        nullptr, nullptr);
      CaseInput input;
      input.ct = &c.ct;
      input.cbct = &c.cbct;
      input.params = params;
      input.outputs.warped = mode == Mode::Disc;  // the mask census reads DISC's warped CT
      input.outputs.maps = false;
      CaseResult r = RegisterCase(input, context);
      outcome.runs.push_back(SummariseRun(name, r));
      MethodResult m;
      m.name = name;
      m.field = r.CompositeField();
      m.deformedCt = std::move(r.deformedCt);
      if (mode == Mode::Disc)
      {
        outcome.diagnostics = DiagnoseDisc(c, r, params);
        m.corrected = std::move(r.registration.correctedFixed);
      }
      results.push_back(std::move(m));
    }
    RunPeersOnCase(options, c, tag, log, outcome.runs, results, outcome.peerFailures);
    if (options.identity)
    {
      outcome.identity = RunIdentity(options, c, tag, log);
    }
    if (options.artefactFree)
    {
      outcome.artefactFree = RunArtefactFree(options, c, tag, log);
    }

    log(LogLevel::Info, tag + ": scoring");
    EdgeMetric edges = [](const Image& a, const Image& b, const Mask& region) { return EdgeRmse(a, b, region); };
    outcome.evaluation = EvaluateCase(c, results, edges, options.threads);
    // The pipeline's rigid pre-alignment alone, to tell its share of the error from the DIR's.
    const Geometry& grid = c.cbct.geometry;
    DisplacementField rigidOnly(grid);
    for (int k = 0; k < grid.size[2]; k++)
      for (int j = 0; j < grid.size[1]; j++)
        for (int i = 0; i < grid.size[0]; i++)
        {
          Vec3 x = grid.IndexToPoint({{double(i), double(j), double(k)}});
          Vec3 y = outcome.runs[0].rigid.transform.Apply(x);
          Vec3 u = grid.LpsToAxes({{y[0] - x[0], y[1] - x[1], y[2] - x[2]}});
          for (int a = 0; a < 3; a++)
          {
            rigidOnly.axis[a][grid.Index(i, j, k)] = static_cast<float>(u[a]);
          }
        }
    outcome.evaluation.results.insert(outcome.evaluation.results.begin() + 1,
                                      ScoreResult(TruthOf(c), "rigid (ITK)", rigidOnly, nullptr, options.threads));
    std::vector<std::pair<std::string, const DisplacementField*>> fields{{"rigid (ITK)", &rigidOnly}};
    for (const MethodResult& m : results)
    {
      fields.emplace_back(m.name, &m.field);
    }
    AddTissueErrors(outcome.diagnostics, c, fields);

    // Pictures.
    const MethodResult& disc = results[0];
    const MethodResult& demons = results[1];
    const Image& ctOriginal = outcome.evaluation.ctOriginal;
    const int k = outcome.slice = TumourSlice(c);
    const std::string folder = name;
    fs::create_directories(fs::path(reportFolder) / folder);
    auto save = [&](const std::string& name, const Picture& p, const std::string& caption) {
      WritePng((fs::path(reportFolder) / folder / name).string(), p.width, p.height, 3, p.rgb);
      outcome.figures.push_back({folder + "/" + name, caption});
    };
    const Mask body = StructureMask(c.cbctLabels, Label_Body);
    const Mask bodyFov = And(body, c.cbctFov);
    save("images.png",
         SideBySide({GreySlice(ctOriginal, k, kLow, kHigh), GreySlice(c.cbct, k, kLow, kHigh),
                     GreySlice(disc.corrected, k, kLow, kHigh), GreySlice(c.cbctPrimary, k, kLow, kHigh)}),
         "Transverse slice " + std::to_string(k) + " (window -300..400 HU): CT after set-up correction | CBCT | "
         "CBCT corrected by DISC | artifact-free treatment anatomy (primary).");
    save("checkerboards.png",
         SideBySide({Checkerboard(ctOriginal, c.cbct, k, kLow, kHigh, 16), Checkerboard(demons.deformedCt, c.cbct, k, kLow, kHigh, 16),
                     Checkerboard(disc.deformedCt, disc.corrected, k, kLow, kHigh, 16)}),
         "Checkerboards (16-voxel tiles): CT_original / CBCT_original | CT_demons / CBCT_original | "
         "CT_DISC / CBCT_corrected.");
    save("differences.png",
         SideBySide({DifferenceSlice(ctOriginal, c.cbct, c.cbctFov, k, 500),
                     DifferenceSlice(demons.deformedCt, c.cbct, c.cbctFov, k, 500),
                     DifferenceSlice(disc.deformedCt, disc.corrected, c.cbctFov, k, 500)}),
         "Differences, -500 (blue) .. 0 (white) .. +500 HU (red), grey outside the CBCT field of view: "
         "CT_original - CBCT_original | CT_demons - CBCT_original | CT_DISC - CBCT_corrected.");
    save("hu-errors.png",
         SideBySide({DifferenceSlice(c.cbct, c.cbctPrimary, c.cbctFov, k, 500),
                     DifferenceSlice(disc.corrected, c.cbctPrimary, c.cbctFov, k, 500)}),
         "HU error against the primary, -500..500 HU: CBCT_original - primary | CBCT_corrected - primary.");
    save("field-errors.png",
         SideBySide({HeatSlice(FieldErrorMap(demons.field, c.truth, body), body, k, 5),
                     HeatSlice(FieldErrorMap(disc.field, c.truth, body), body, k, 5)}),
         "Field error |u - truth| inside the body, 0 (black) .. 5 mm (white), blue outside the body: "
         "plain demons | DISC.");
    save("histograms.png",
         Histograms({{&c.cbctPrimary, {{0, 0, 0}}}, {&c.cbct, {{220, 0, 0}}}, {&disc.corrected, {{0, 90, 255}}},
                     {&disc.deformedCt, {{0, 170, 0}}}},
                    bodyFov, -1000, 1500, 125, 500, 200),
         "HU histograms inside the body within the field of view, -1000..1500 HU (grid lines every 250 HU, "
         "darker at 0): primary (black), CBCT original (red), CBCT corrected by DISC (blue), CT_DISC (green).");
    return outcome;
  }
}
