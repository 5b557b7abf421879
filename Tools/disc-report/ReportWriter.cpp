#include "ReportWriter.h"

#include "Exception.h"
#include "ScoresJson.h"
#include "ScoresTable.h"

#include <json/json.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

namespace disc
{
  namespace
  {
    namespace fs = std::filesystem;

    const ResultScores& Result(const CaseOutcome& c, const std::string& method)
    {
      for (const auto& r : c.evaluation.results)
      {
        if (r.method == method)
        {
          return r;
        }
      }
      throw Exception(ErrorKind::Internal, "report: no result for " + method);
    }

    const ResultScores* FindResult(const CaseOutcome& c, const std::string& method)
    {
      for (const auto& r : c.evaluation.results)
      {
        if (r.method == method)
        {
          return &r;
        }
      }
      return nullptr;
    }

    const MethodRun* FindRun(const CaseOutcome& c, const std::string& method)
    {
      for (const auto& r : c.runs)
      {
        if (r.name == method)
        {
          return &r;
        }
      }
      return nullptr;
    }

    // Every method scored on some case, in the order the cases list them.
    std::vector<std::string> Methods(const std::vector<CaseOutcome>& cases)
    {
      std::vector<std::string> methods;
      for (const auto& c : cases)
      {
        for (const auto& r : c.evaluation.results)
        {
          if (std::find(methods.begin(), methods.end(), r.method) == methods.end())
          {
            methods.push_back(r.method);
          }
        }
      }
      return methods;
    }

    const PairScores& Pair(const CaseOutcome& c, const std::string& name)
    {
      for (const auto& p : c.evaluation.pairs)
      {
        if (p.name == name)
        {
          return p;
        }
      }
      throw Exception(ErrorKind::Internal, "report: no image pair " + name);
    }

    double MeanDice(const ResultScores& r)
    {
      double sum = 0;
      for (const auto& s : r.structures)
      {
        sum += s.dice;
      }
      return r.structures.empty() ? NAN : sum / r.structures.size();
    }

    struct Target
    {
      std::string text;
      std::vector<std::string> values;  // per case
      bool met = true;
    };

    std::vector<Target> Acceptance(const std::vector<CaseOutcome>& cases)
    {
      Target field{"DISC field error inside the body: mean <= 0.8 mm and p95 <= 2.0 mm", {}};
      Target folding{"DISC: no folding (min det J > 0) and mean Dice >= 0.94", {}};
      Target peers{"DISC ahead of every peer (mean field error inside the body)", {}};
      Target worse{"plain demons worse than DISC (mean field error inside the body)", {}};
      Target mae{"HU MAE of the corrected CBCT vs primary at least 50% below the original CBCT's", {}};
      Target images{"DISC ahead of plain demons on NMI, FSIM and edge RMSE (CT_DISC-CBCT_corrected vs "
                    "CT_demons-CBCT_original)", {}};
      Target identity{"CBCT to its own primary (truth = identity): DISC moves the field < 0.3 mm mean", {}};
      for (const auto& c : cases)
      {
        const ResultScores& d = Result(c, "DISC");
        const ResultScores& p = Result(c, "demons");
        bool ok = d.fieldErrorBody.mean <= 0.8 && d.fieldErrorBody.p95 <= 2.0;
        field.met = field.met && ok;
        field.values.push_back(FormatNumber(d.fieldErrorBody.mean, 2) + " / " + FormatNumber(d.fieldErrorBody.p95, 2) +
                               " mm" + (ok ? "" : " (no)"));
        ok = d.jacobian.min > 0 && MeanDice(d) >= 0.94;
        folding.met = folding.met && ok;
        folding.values.push_back(FormatNumber(d.jacobian.min, 3) + ", " + FormatNumber(MeanDice(d), 3) + (ok ? "" : " (no)"));
        std::string versus;
        ok = true;
        for (const auto& r : c.evaluation.results)
        {
          if (r.method == "elastix" || r.method == "plastimatch")
          {
            const bool ahead = d.fieldErrorBody.mean < r.fieldErrorBody.mean;
            ok = ok && ahead;
            versus += (versus.empty() ? "" : ", ") + r.method + " " + FormatNumber(r.fieldErrorBody.mean, 2) +
                      (ahead ? "" : " (no)");
          }
        }
        for (const auto& failure : c.peerFailures)
        {
          // A peer that failed cannot be compared: the target stays unmet, and the cell says why.
          versus += (versus.empty() ? "" : ", ") + failure.substr(0, failure.find(':')) + " failed (no)";
        }
        ok = ok && c.peerFailures.empty();
        peers.met = peers.met && ok && !versus.empty();
        peers.values.push_back(versus.empty() ? "no peer run" : versus + " vs " + FormatNumber(d.fieldErrorBody.mean, 2) + " mm");
        ok = p.fieldErrorBody.mean > d.fieldErrorBody.mean;
        worse.met = worse.met && ok;
        worse.values.push_back(FormatNumber(p.fieldErrorBody.mean, 2) + " vs " + FormatNumber(d.fieldErrorBody.mean, 2) +
                               " mm (" + FormatNumber(p.fieldErrorBody.mean / d.fieldErrorBody.mean, 2) + "x)" +
                               (ok ? "" : " (no)"));
        double reduction = 1 - d.maeCorrected / c.evaluation.maeOriginal;
        ok = reduction >= 0.5;
        mae.met = mae.met && ok;
        mae.values.push_back(FormatNumber(c.evaluation.maeOriginal, 1) + " -> " + FormatNumber(d.maeCorrected, 1) +
                             " HU (-" + FormatNumber(100 * reduction, 0) + "%)" + (ok ? "" : " (no)"));
        const PairScores& a = Pair(c, "CT_DISC-CBCT_corrected");
        const PairScores& b = Pair(c, "CT_demons-CBCT_original");
        bool nmi = a.nmi > b.nmi, fsim = a.fsim.mean > b.fsim.mean, edge = a.edgeRmse < b.edgeRmse;
        ok = nmi && fsim && edge;
        images.met = images.met && ok;
        images.values.push_back(std::string("NMI ") + (nmi ? "yes" : "no") + ", FSIM " + (fsim ? "yes" : "no") +
                                ", edges " + (edge ? "yes" : "no"));
        ok = false;
        std::string moved = "not run";
        for (const auto& i : c.identity)
        {
          if (i.method == "DISC")
          {
            ok = i.motion.mean < 0.3;
            moved = FormatNumber(i.motion.mean, 2) + " mm" + (ok ? "" : " (no)");
          }
        }
        identity.met = identity.met && ok;
        identity.values.push_back(moved);
      }
      return {field, folding, peers, worse, mae, images, identity};
    }

    // One cell of the side-by-side table: mean / p95 mm, min det J, mean Dice, seconds.
    std::string SideBySideCell(const CaseOutcome& c, const std::string& method)
    {
      const ResultScores* r = FindResult(c, method);
      if (!r)
      {
        return "failed";
      }
      std::string cell = FormatNumber(r->fieldErrorBody.mean, 2) + " / " + FormatNumber(r->fieldErrorBody.p95, 2) +
                         ", det " + FormatNumber(r->jacobian.min, 2) + ", Dice " + FormatNumber(MeanDice(*r), 3);
      if (const MethodRun* run = FindRun(c, method))
      {
        cell += ", " + FormatNumber(run->seconds, 0) + " s";
      }
      return cell;
    }

    std::string DiagnosticsSection(const CaseOutcome& c)
    {
      const CaseDiagnostics& d = c.diagnostics;
      std::string md = "Field error per region of the body (mean / p95 mm; regions from the artefact-free primary, first "
                       "match wins: outside the FOV, within 10 mm of the FOV's border, within 3 mm of air (< -400 HU), bone "
                       "(> 200 HU), soft tissue; then the body's valid voxels DISC's final mask rejects or keeps):\n\n"
                       "| region | voxels |";
      std::string rule = "|---|---|";
      if (!d.tissues.empty())
      {
        for (const auto& m : d.tissues[0].methods)
        {
          md += " " + m + " |";
          rule += "---|";
        }
      }
      md += "\n" + rule + "\n";
      for (const auto& t : d.tissues)
      {
        md += "| " + t.region + " | " + std::to_string(t.voxels) + " |";
        for (const auto& e : t.errors)
        {
          md += " " + FormatNumber(e.mean, 2) + " / " + FormatNumber(e.p95, 2) + " |";
        }
        md += "\n";
      }
      md += "\nDISC's mask xi (eq. 7) at the final field, recomputed with the engine's formulas: dHU = " +
            FormatNumber(d.deltaHU, 1) + ", HU0 = " + FormatNumber(d.hu0, 1) + ", median(a) = " + FormatNumber(d.medianA, 3) +
            ", a in [" + FormatNumber(d.aMin, 3) + ", " + FormatNumber(d.aMax, 3) + "]. Shares of the region's valid voxels "
            "(the reasons overlap; \"only\" = that reason alone):\n\n"
            "| region | valid voxels | rejected | degenerate patch | abs(Im - Is) > HU0 | a out of range | only HU0 | only a |\n"
            "|---|---|---|---|---|---|---|---|\n";
      for (const auto& r : d.mask)
      {
        const double n = static_cast<double>(r.census.valid);
        auto share = [&](size_t count) { return FormatNumber(n > 0 ? 100.0 * count / n : NAN, 1) + " %"; };
        md += "| " + r.region + " | " + std::to_string(r.census.valid) + " | " + share(r.census.masked) + " | " +
              share(r.census.degenerate) + " | " + share(r.census.huDifference) + " | " + share(r.census.aOutOfRange) +
              " | " + share(r.census.onlyHuDifference) + " | " + share(r.census.onlyAOutOfRange) + " |\n";
      }
      md += "\nDISC's levels (the engine's log: share of valid voxels masked at the first and last iteration, l at the "
            "last):\n\n| level | iterations | masked, first | masked, last | l, last |\n|---|---|---|---|---|\n";
      for (const auto& l : d.levels)
      {
        md += "| " + std::to_string(l.level) + " | " + std::to_string(l.iterations) + " | " +
              FormatNumber(100 * l.firstMaskedFraction, 1) + " % | " + FormatNumber(100 * l.lastMaskedFraction, 1) +
              " % | " + FormatNumber(l.lastL, 5) + " |\n";
      }
      if (!c.identity.empty())
      {
        md += "\nTruth = identity (the CBCT registered to its own artefact-free primary): how far the field moves "
              "inside the body.\n\n| method | composite mean / p95 / max (mm) | deformable part mean / p95 (mm) | rigid "
              "rotation (deg) | rigid translation (mm) | seconds |\n|---|---|---|---|---|---|\n";
        for (const auto& i : c.identity)
        {
          md += "| " + i.method + " | " + FormatNumber(i.motion.mean, 2) + " / " + FormatNumber(i.motion.p95, 2) + " / " +
                FormatNumber(i.motion.max, 2) + " | " + FormatNumber(i.deformable.mean, 2) + " / " +
                FormatNumber(i.deformable.p95, 2) + " | " + FormatNumber(i.rigidDegrees, 3) + " | " +
                FormatNumber(i.rigidMm, 2) + " | " + FormatNumber(i.seconds, 1) + " |\n";
        }
      }
      if (!c.artefactFree.empty())
      {
        md += "\nThe CT registered to the artefact-free primary CBCT inside the same field of view (the same truth): "
              "the deformation model's own error; the rest of the error with the CBCT is the artefacts' share.\n\n"
              "| method | with the CBCT, mean / p95 (mm) | artefact-free, mean / p95 (mm) | artefacts' share of the mean "
              "| seconds |\n|---|---|---|---|---|\n";
        for (const auto& a : c.artefactFree)
        {
          const ResultScores* r = FindResult(c, a.method);
          const double withCbct = r ? r->fieldErrorBody.mean : NAN;
          md += "| " + a.method + " | " +
                (r ? FormatNumber(withCbct, 2) + " / " + FormatNumber(r->fieldErrorBody.p95, 2) : "n/a") + " | " +
                FormatNumber(a.error.mean, 2) + " / " + FormatNumber(a.error.p95, 2) + " | " +
                FormatNumber(withCbct - a.error.mean, 2) + " mm | " + FormatNumber(a.seconds, 1) + " |\n";
        }
      }
      return md + "\n";
    }

    Json::Value Stats(const ErrorStats& e)
    {
      Json::Value j;
      j["mean"] = e.mean;
      j["p95"] = e.p95;
      j["max"] = e.max;
      j["count"] = Json::UInt64(e.count);
      return j;
    }

    Json::Value DiagnosticsJson(const CaseOutcome& c)
    {
      const CaseDiagnostics& d = c.diagnostics;
      Json::Value j;
      j["deltaHU"] = d.deltaHU;
      j["hu0"] = d.hu0;
      j["medianA"] = d.medianA;
      j["aMin"] = d.aMin;
      j["aMax"] = d.aMax;
      for (const auto& t : d.tissues)
      {
        Json::Value e;
        e["region"] = t.region;
        e["voxels"] = Json::UInt64(t.voxels);
        for (size_t m = 0; m < t.methods.size(); m++)
        {
          e["fieldError"][t.methods[m]] = Stats(t.errors[m]);
        }
        j["regions"].append(e);
      }
      for (const auto& r : d.mask)
      {
        Json::Value e;
        e["region"] = r.region;
        e["valid"] = Json::UInt64(r.census.valid);
        e["masked"] = Json::UInt64(r.census.masked);
        e["degenerate"] = Json::UInt64(r.census.degenerate);
        e["huDifference"] = Json::UInt64(r.census.huDifference);
        e["aOutOfRange"] = Json::UInt64(r.census.aOutOfRange);
        e["onlyHuDifference"] = Json::UInt64(r.census.onlyHuDifference);
        e["onlyAOutOfRange"] = Json::UInt64(r.census.onlyAOutOfRange);
        j["mask"].append(e);
      }
      for (const auto& l : d.levels)
      {
        Json::Value e;
        e["level"] = l.level;
        e["iterations"] = l.iterations;
        e["firstMaskedFraction"] = l.firstMaskedFraction;
        e["lastMaskedFraction"] = l.lastMaskedFraction;
        e["lastL"] = l.lastL;
        j["levels"].append(e);
      }
      for (const auto& i : c.identity)
      {
        Json::Value e;
        e["method"] = i.method;
        e["seconds"] = i.seconds;
        e["motion"] = Stats(i.motion);
        e["deformable"] = Stats(i.deformable);
        e["rigidDegrees"] = i.rigidDegrees;
        e["rigidMm"] = i.rigidMm;
        j["identity"].append(e);
      }
      for (const auto& a : c.artefactFree)
      {
        Json::Value e;
        e["method"] = a.method;
        e["seconds"] = a.seconds;
        e["fieldErrorBody"] = Stats(a.error);
        j["artefactFree"].append(e);
      }
      return j;
    }

    std::string RealCaseSection(const RealCaseOutcome& r)
    {
      std::string md = "## Real case: " + r.folder + "\n\nTCIA Pancreatic-CT-CBCT-SEG (Hong et al., Sci Data 2022, CC BY "
                       "4.0), patient 001: planning CT and the Varian OBI CBCT CB07 with expert contours on both. No "
                       "ground-truth field: the CT's contours are propagated as the product does it (rasterised on "
                       "the CT, pulled through R(x + u(x)), re-contoured on the CBCT) and scored against the expert's "
                       "CBCT contours, inside the voxels where both images have data (" +
                       FormatNumber(100 * r.validShare, 1) + "% of the CBCT grid).";
      for (const auto& run : r.runs)
      {
        md += " " + run.name + ": " + FormatNumber(run.seconds, 1) + " s (deformable " +
              FormatNumber(run.deformableSeconds, 1) + " s on " + run.backend + "; rigid rotation " +
              FormatNumber(run.rigid.transform.RotationAngleDegrees(), 2) + " deg, translation (" +
              FormatNumber(run.rigid.transform.translation[0], 1) + ", " + FormatNumber(run.rigid.transform.translation[1], 1) +
              ", " + FormatNumber(run.rigid.transform.translation[2], 1) + ") mm).";
      }
      md += "\n\n| CT structure | CBCT expert structure | Dice delivered | Dice rigid only | Dice demons | Dice DISC | "
            "HD95 delivered (mm) | HD95 rigid only (mm) | HD95 demons (mm) | HD95 DISC (mm) |\n"
            "|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& s : r.structures)
      {
        md += "| " + s.ctName + " | " + s.cbctName;
        for (double d : s.dice)
        {
          md += " | " + FormatNumber(d, 3);
        }
        for (double h : s.hd95)
        {
          md += " | " + FormatNumber(h, 1);
        }
        md += " |\n";
      }
      md += "\n" + PairTable(r.pairs) + "\n";
      for (const auto& f : r.figures)
      {
        md += "![" + f.file + "](" + f.file + ")\n\n" + f.caption + "\n\n";
      }
      return md;
    }

    Json::Value RealCaseJson(const RealCaseOutcome& r)
    {
      Json::Value j;
      j["folder"] = r.folder;
      j["validShare"] = r.validShare;
      for (const auto& s : r.structures)
      {
        Json::Value e;
        e["ctName"] = s.ctName;
        e["cbctName"] = s.cbctName;
        const char* methods[4] = {"delivered", "rigidOnly", "demons", "DISC"};
        for (int m = 0; m < 4; m++)
        {
          e["dice"][methods[m]] = std::isfinite(s.dice[m]) ? Json::Value(s.dice[m]) : Json::Value();
          e["hd95Mm"][methods[m]] = std::isfinite(s.hd95[m]) ? Json::Value(s.hd95[m]) : Json::Value();
        }
        j["structures"].append(e);
      }
      j["pairs"] = ScoresToJson(r.pairs);
      for (const auto& run : r.runs)
      {
        Json::Value e;
        e["method"] = run.name;
        e["seconds"] = run.seconds;
        e["deformableSeconds"] = run.deformableSeconds;
        j["runs"].append(e);
      }
      return j;
    }

    std::string Now()
    {
      std::time_t t = std::time(nullptr);
      char buffer[64];
      std::strftime(buffer, sizeof(buffer), "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
      return buffer;
    }

    std::string GridText(const Geometry& g)
    {
      return std::to_string(g.size[0]) + "x" + std::to_string(g.size[1]) + "x" + std::to_string(g.size[2]) + " (" +
             FormatNumber(g.spacing[0], 2) + " x " + FormatNumber(g.spacing[1], 2) + " x " + FormatNumber(g.spacing[2], 2) +
             " mm)";
    }

    std::string SetupText(const ReportOptions& o)
    {
      const CaseOptions& c = o.caseOptions;
      const ScanOptions& s = c.physics;
      const RegistrationParams& p = o.params;
      std::string t;
      t += "- Phantom: head and neck (body, fat and muscle, vertebrae with discs and spinal canal, mandible, airway, "
           "parotids, tumour, mild texture). CT grid " + GridText(c.ctGrid) + ", CBCT grid " + GridText(c.cbctGrid) + ".\n";
      t += "- Truth: random smooth field (each component <= " + FormatNumber(c.deformation.randomAmplitudeMm, 1) +
           " mm, wavelengths " + FormatNumber(c.deformation.minWavelengthMm, 0) + "-" +
           FormatNumber(c.deformation.maxWavelengthMm, 0) + " mm), tumour shrinking by " +
           FormatNumber(100 * c.deformation.tumourShrink, 0) + "% and left parotid by " +
           FormatNumber(100 * c.deformation.glandShrink, 0) + "% of their radius, head flexion " +
           FormatNumber(c.deformation.flexionDegrees, 1) + " deg, set-up offset (" +
           FormatNumber(c.rigidTranslationMm[0], 1) + ", " + FormatNumber(c.rigidTranslationMm[1], 1) + ", " +
           FormatNumber(c.rigidTranslationMm[2], 1) + ") mm and (" + FormatNumber(c.rigidRotationDegrees[0], 1) + ", " +
           FormatNumber(c.rigidRotationDegrees[1], 1) + ", " + FormatNumber(c.rigidRotationDegrees[2], 1) + ") deg.\n";
      if (c.model == CbctModel::Physics)
      {
        t += "- CBCT by physics: SAD " + FormatNumber(s.geometry.sourceAxisMm, 0) + " mm, SDD " +
             FormatNumber(s.geometry.sourceDetectorMm, 0) + " mm, panel " + FormatNumber(s.geometry.panelWidthMm, 0) + " x " +
             FormatNumber(s.geometry.panelHeightMm, 0) + " mm (" + std::to_string(s.geometry.detectorColumns) + " x " +
             std::to_string(s.geometry.detectorRows) + " pixels, offset " + FormatNumber(s.geometry.panelOffsetMm, 0) +
             " mm), " + std::to_string(s.geometry.views) + " views over " + FormatNumber(s.geometry.arcDegrees, 0) +
             " deg, bowtie " + (s.bowtie ? "on" : "off") + ", SPR " + FormatNumber(s.scatterToPrimary, 2) +
             " (Gaussian kernel sigma " + FormatNumber(s.scatterSigmaMm, 0) + " mm), " +
             FormatNumber(s.photonsPerPixel, 0) + " photons per pixel, Poisson noise, FDK (ramp x Hann).\n";
      }
      else
      {
        t += "- CBCT by the analytic model (bias fields, cupping, offset, noise): not the reference physics model.\n";
      }
      t += "- Cases read with --case (real planning CTs as the anatomy) have their own grids and truth (no organ "
           "shrinkage, the body as the only structure); see case.json in their folder.\n";
      t += "- Registration: the CT-CBCT pipeline (ITK rigid pre-alignment, resampling, then the engine) with these "
           "parameters: " + std::to_string(p.levels) + " levels, at most " + std::to_string(p.maxIterationsPerLevel) +
           " iterations per level, stop when l(k-" + std::to_string(p.stopWindow) + ") - l(k) <= " +
           FormatNumber(p.stopEpsilon, 5) +
           (p.stopRelative > 0 ? " or <= " + FormatNumber(p.stopRelative, 2) + " l(k-" + std::to_string(p.stopWindow) + ")"
                               : std::string()) +
           (p.StopWindowOfLevel(0) != p.stopWindow
              ? " (window " + std::to_string(p.StopWindowOfLevel(0)) + " on the full-resolution level)"
              : std::string()) +
           ", field smoothing sigma " + FormatNumber(p.smoothingSigma, 2) +
           " voxels, no force below " + FormatNumber(p.intensityDifferenceThreshold, 1) + " HU, patch radius " +
           std::to_string(p.patchRadius[0]) + ", fill radius " + std::to_string(p.fillRadius[0]) + "," +
           std::to_string(p.fillRadius[1]) + "," + std::to_string(p.fillRadius[2]) + ", h " + FormatNumber(p.fillH, 0) +
           " HU, HU0 = max(2 |dHU|, " + FormatNumber(p.hu0Floor, 0) + ") unless set (" + FormatNumber(p.hu0, 0) +
           "), a in [" + FormatNumber(p.aMinFactor, 2) + ", " + FormatNumber(p.aMaxFactor, 2) + "] x median(a), rigid " +
           (p.rigid.enabled ? std::to_string(p.rigid.levels) + " levels x " + std::to_string(p.rigid.iterationsPerLevel) +
                                " iterations, sampling " + FormatNumber(p.rigid.samplingFraction, 3)
                            : std::string("off")) +
           ". Plain demons: the same with the correction off.\n";
      t += "- Peers (each with its own rigid stage, parameter files in " + o.peers.parameterFolder + "): ";
      for (const auto& name : o.peers.names)
      {
        t += name == "elastix" ? "elastix (Euler then B-spline, Mattes MI, elastix-rigid.txt + elastix-bspline.txt); "
                               : "plastimatch (rigid, then ITK diffeomorphic demons with histogram matching, "
                                 "plastimatch-demons.txt); ";
      }
      t += o.peers.names.empty() ? "none.\n" : "fixed = CBCT with its field-of-view mask, moving = CT.\n";
      t += "- Metrics: field error and Jacobian against the known truth (composite mapping, pull, LPS mm); Dice and "
           "HD95 (pooled surface distances, 95th percentile) of the CT structures pulled through each field against "
           "the truth's; HU MAE inside the body within the CBCT field of view; NMI = 2 I(A;B) / (H(A) + H(B)) on a "
           "64 x 64-bin joint histogram over [-1000, 1000] HU; FSIM (Zhang et al. 2011, reference parameters) per "
           "transverse slice on [-1000, 1000] HU -> 0..255; RMSE of ITK Canny edge maps (variance 2 mm^2, thresholds "
           "4 / 10); image metrics inside the CBCT field of view. \"set-up only\" is the known rigid offset alone, "
           "\"rigid (ITK)\" the pipeline's rigid pre-alignment alone.\n";
      return t;
    }
  }

  bool WriteReport(const ReportOptions& options, const std::vector<CaseOutcome>& cases, const RealCaseOutcome* real,
                   const std::string& folder)
  {
    std::vector<Target> targets = cases.empty() ? std::vector<Target>() : Acceptance(cases);
    bool allMet = !cases.empty();
    std::string md = "# DISC test-bed report\n\nGenerated " + Now() + " by `" + options.commandLine + "` on " +
                     std::to_string(std::thread::hardware_concurrency()) + " hardware threads.\n\n## Set-up\n\n" +
                     SetupText(options) + "\n## Acceptance (the issue's targets)\n\n| target |";
    std::string rule = "|---|";
    for (const auto& c : cases)
    {
      md += " " + c.name + " |";
      rule += "---|";
    }
    md += " met |\n" + rule + "---|\n";
    for (const auto& t : targets)
    {
      md += "| " + t.text + " |";
      for (const auto& v : t.values)
      {
        md += " " + v + " |";
      }
      md += std::string(" **") + (t.met ? "yes" : "NO") + "** |\n";
      allMet = allMet && t.met;
    }

    if (!cases.empty())
    {
      const std::vector<std::string> methods = Methods(cases);
      md += "\n## Side by side (field error inside the body mean / p95 mm, min det J, mean Dice, wall seconds on " +
            std::to_string(std::thread::hardware_concurrency()) + " threads)\n\n| case |";
      std::string sideRule = "|---|";
      for (const auto& m : methods)
      {
        md += " " + m + " |";
        sideRule += "---|";
      }
      md += "\n" + sideRule + "\n";
      for (const auto& c : cases)
      {
        md += "| " + c.name + " |";
        for (const auto& m : methods)
        {
          md += " " + SideBySideCell(c, m) + " |";
        }
        md += "\n";
      }
      md += "\nSeconds: the whole pipeline (rigid, resampling, deformable) for DISC and demons, the subprocesses "
            "(rigid stage included) for the peers; \"rigid (ITK)\" is DISC's rigid stage alone.\n";
      md += "\n## Summary over the cases (means)\n\n| quantity |";
      for (const auto& m : methods)
      {
        md += " " + m + " |";
      }
      md += "\n" + sideRule + "\n";
      auto mean = [&](auto f) {
        double s = 0;
        int n = 0;
        for (const auto& c : cases)
        {
          const double v = f(c);
          if (std::isfinite(v))
          {
            s += v;
            n++;
          }
        }
        return n ? s / n : NAN;
      };
      for (const auto& [label, getter, digits] :
           std::vector<std::tuple<std::string, std::function<double(const ResultScores&)>, int>>{
             {"field error mean, body (mm)", [](const ResultScores& r) { return r.fieldErrorBody.mean; }, 2},
             {"field error p95, body (mm)", [](const ResultScores& r) { return r.fieldErrorBody.p95; }, 2},
             {"field error mean, body in FOV (mm)", [](const ResultScores& r) { return r.fieldErrorBodyFov.mean; }, 2},
             {"field error p95, body in FOV (mm)", [](const ResultScores& r) { return r.fieldErrorBodyFov.p95; }, 2},
             {"min det J", [](const ResultScores& r) { return r.jacobian.min; }, 3},
             {"mean Dice over structures", [](const ResultScores& r) { return MeanDice(r); }, 3}})
      {
        md += "| " + label + " |";
        for (const auto& method : methods)
        {
          md += " " + FormatNumber(mean([&](const CaseOutcome& c) {
                                     const ResultScores* r = FindResult(c, method);
                                     return r ? getter(*r) : NAN;
                                   }),
                                   digits) +
                " |";
        }
        md += "\n";
      }
      md += "\n| image pair | NMI | FSIM | edge RMSE |\n|---|---|---|---|\n";
      for (const auto& p : cases[0].evaluation.pairs)
      {
        auto over = [&](auto f) {
          return mean([&](const CaseOutcome& c) -> double {
            for (const auto& q : c.evaluation.pairs)
            {
              if (q.name == p.name)
              {
                return f(q);
              }
            }
            return NAN;
          });
        };
        md += "| " + p.name + " | " + FormatNumber(over([](const PairScores& q) { return q.nmi; }), 4) + " | " +
              FormatNumber(over([](const PairScores& q) { return q.fsim.mean; }), 4) + " | " +
              FormatNumber(over([](const PairScores& q) { return q.edgeRmse; }), 4) + " |\n";
      }
    }

    Json::Value json;
    json["commandLine"] = options.commandLine;
    json["allTargetsMet"] = allMet;
    Json::Value jsonCases(Json::arrayValue);
    for (const auto& c : cases)
    {
      md += "\n## " + c.name + "\n\n" + c.source + ". Simulation " + FormatNumber(c.simulateSeconds, 1) + " s.";
      Json::Value jc;
      jc["name"] = c.name;
      jc["source"] = c.source;
      jc["seed"] = Json::UInt64(c.seed);
      jc["simulateSeconds"] = c.simulateSeconds;
      for (const auto& r : c.runs)
      {
        std::string levels;
        for (int n : r.iterationsPerLevel)
        {
          levels += (levels.empty() ? "" : "/") + std::to_string(n);
        }
        if (r.backend == "subprocess")
        {
          md += " " + r.name + ": " + FormatNumber(r.seconds, 1) + " s (subprocess, its own rigid stage).";
          Json::Value jr;
          jr["method"] = r.name;
          jr["seconds"] = r.seconds;
          jc["runs"].append(jr);
          continue;
        }
        md += " " + r.name + ": " + FormatNumber(r.seconds, 1) + " s in all (deformable " +
              FormatNumber(r.deformableSeconds, 1) + " s on " + r.backend + ", iterations per level " + levels +
              "; rigid " + FormatNumber(r.rigid.seconds, 1) + " s, rotation " +
              FormatNumber(r.rigid.transform.RotationAngleDegrees(), 2) + " deg).";
        Json::Value jr;
        jr["method"] = r.name;
        jr["seconds"] = r.seconds;
        jr["deformableSeconds"] = r.deformableSeconds;
        jr["backend"] = r.backend;
        jc["runs"].append(jr);
      }
      for (const auto& f : c.peerFailures)
      {
        md += " Failed: " + f + ".";
        jc["peerFailures"].append(f);
      }
      md += "\n\n" + FieldTable(c.evaluation.results, c.evaluation.maeOriginal) + "\n" +
            StructureTable(c.evaluation.results) + "\n" + PairTable(c.evaluation.pairs) + "\n" + DiagnosticsSection(c);
      jc["diagnostics"] = DiagnosticsJson(c);
      for (const auto& f : c.figures)
      {
        md += "![" + f.file + "](" + f.file + ")\n\n" + f.caption + "\n\n";
      }
      jc["huMaeOriginalVsPrimary"] = c.evaluation.maeOriginal;
      for (const auto& r : c.evaluation.results)
      {
        jc["results"].append(ScoresToJson(r));
      }
      jc["pairs"] = ScoresToJson(c.evaluation.pairs);
      jsonCases.append(jc);
    }
    json["cases"] = jsonCases;
    if (real)
    {
      md += RealCaseSection(*real);
      json["realCase"] = RealCaseJson(*real);
    }

    md += "## Closing note\n\n";
    if (cases.empty())
    {
      md += "No simulated case was run, so the targets were not measured.\n";
    }
    else if (allMet)
    {
      md += "Every target was met on every case.\n";
    }
    else
    {
      md += "Not every target was met; the evaluation was not changed to pass. Targets missed:\n\n";
      for (const auto& t : targets)
      {
        if (!t.met)
        {
          md += "- " + t.text + "\n";
        }
      }
    }

    std::ofstream mdOut((fs::path(folder) / "report.md").string());
    mdOut << md;
    std::ofstream jsonOut((fs::path(folder) / "report.json").string());
    jsonOut << Json::StyledWriter().write(json);
    if (!mdOut || !jsonOut)
    {
      throw Exception(ErrorKind::BadInput, "cannot write the report into " + folder);
    }
    return allMet;
  }
}
