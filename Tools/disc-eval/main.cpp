// disc-eval: scores registration results against a synthetic case's truth (see --help).
#include "CannyEdges.h"
#include "CaseFiles.h"
#include "Evaluation.h"
#include "Exception.h"
#include "ItkImageIo.h"
#include "NumberOption.h"
#include "ScoresJson.h"
#include "ScoresTable.h"

#include <json/json.h>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;

namespace
{
  const char* kUsage =
    "usage: disc-eval --case CASE_DIR (--disc RESULT_DIR | --demons RESULT_DIR)... [--json FILE] [--threads N]\n"
    "Scores disc-register results against the truth of a disc-simulate case: field error (mean, p95, max\n"
    "inside the body, and inside the body within the CBCT field of view), Jacobian determinant, Dice and\n"
    "HD95 per structure, HU MAE of the corrected CBCT against the primary, and NMI, FSIM and Canny edge\n"
    "RMSE for the image pairs CT_original-CBCT_original, CT_<method>-CBCT_original and\n"
    "CT_DISC-CBCT_corrected. A result folder holds field.mha (composite, pull, LPS mm), deformed-ct.mha\n"
    "and, for --disc, corrected-cbct.mha. Prints Markdown tables; --json writes the same as JSON.\n";

  struct Arguments
  {
    std::string caseDir;
    std::vector<std::pair<std::string, std::string>> results;  // method, folder
    std::string json;
    int threads = 0;
  };

  Arguments Parse(int argc, char** argv)
  {
    Arguments a;
    for (int i = 1; i < argc; i++)
    {
      std::string arg = argv[i];
      if (arg == "--help" || arg == "-h")
      {
        std::cout << kUsage;
        std::exit(0);
      }
      if (i + 1 >= argc)
      {
        throw disc::Exception(disc::ErrorKind::BadParameter, arg + ": needs a value (see --help)");
      }
      std::string value = argv[++i];
      if (arg == "--case")
      {
        a.caseDir = value;
      }
      else if (arg == "--disc")
      {
        a.results.emplace_back("DISC", value);
      }
      else if (arg == "--demons")
      {
        a.results.emplace_back("demons", value);
      }
      else if (arg == "--json")
      {
        a.json = value;
      }
      else if (arg == "--threads")
      {
        a.threads = disc::cli::ParseInt(arg, value);
      }
      else
      {
        throw disc::Exception(disc::ErrorKind::BadParameter, "unknown option " + arg + " (see --help)");
      }
    }
    if (a.caseDir.empty() || a.results.empty())
    {
      throw disc::Exception(disc::ErrorKind::BadParameter, "--case and at least one of --disc / --demons are required");
    }
    return a;
  }
}

int main(int argc, char** argv)
{
  using namespace disc;
  try
  {
    Arguments args = Parse(argc, argv);
    SyntheticCase c = ReadCaseFiles(args.caseDir);
    std::vector<MethodResult> results;
    for (const auto& [method, folder] : args.results)
    {
      MethodResult r;
      r.name = method;
      r.field = ReadField((fs::path(folder) / "field.mha").string());
      r.deformedCt = ReadImage((fs::path(folder) / "deformed-ct.mha").string());
      if (method == "DISC")
      {
        r.corrected = ReadImage((fs::path(folder) / "corrected-cbct.mha").string());
      }
      if (!r.field.geometry.SameGridAs(c.cbct.geometry, 1e-3))
      {
        throw Exception(ErrorKind::BadInput, folder + ": the field is not on the case's CBCT grid");
      }
      // MetaImage round trips geometry in text: snap to the case's grid within the tolerance.
      r.field.geometry = r.deformedCt.geometry = c.cbct.geometry;
      if (!r.corrected.voxels.empty())
      {
        r.corrected.geometry = c.cbct.geometry;
      }
      results.push_back(std::move(r));
    }
    EdgeMetric edges = [](const Image& a, const Image& b, const Mask& region) { return EdgeRmse(a, b, region); };
    CaseEvaluation e = EvaluateCase(c, results, edges, args.threads);

    std::cout << "## Case " << args.caseDir << "\n\n" << FieldTable(e.results, e.maeOriginal) << "\n"
              << StructureTable(e.results) << "\n" << PairTable(e.pairs)
              << "\nNMI = 2 I(A;B) / (H(A) + H(B)), joint histogram of 64 x 64 bins over [-1000, 1000] HU "
                 "(clamped), inside the CBCT field of view. FSIM on [-1000, 1000] HU -> 0..255 per transverse "
                 "slice; Canny (ITK, variance 2 mm^2, thresholds 4 / 10 on 0..255) edge maps.\n";
    if (!args.json.empty())
    {
      Json::Value j;
      j["case"] = args.caseDir;
      j["huMaeOriginalVsPrimary"] = e.maeOriginal;
      Json::Value list(Json::arrayValue);
      for (const auto& r : e.results)
      {
        list.append(ScoresToJson(r));
      }
      j["results"] = list;
      j["pairs"] = ScoresToJson(e.pairs);
      std::ofstream out(args.json);
      out << Json::StyledWriter().write(j);
      if (!out)
      {
        throw Exception(ErrorKind::BadInput, "cannot write " + args.json);
      }
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-eval: " << e.what() << "\n";
    return 1;
  }
}
