#include "ReportOptions.h"

#include "Exception.h"
#include "NumberOption.h"

#include <sstream>

namespace disc
{
  const char* const kReportUsage =
    "usage: disc-report --out DIR [--seeds 1,2,3] [--size paper|small] [--model physics|analytic]\n"
    "                   [--spr X] [--device auto|cpu|cuda] [--threads N] [--real DIR [--real-shrink F]]\n"
    "Simulates one case per seed, registers each with DISC and with plain demons through the\n"
    "CT-CBCT pipeline (ITK rigid pre-alignment, then the engine), scores both against the truth and\n"
    "writes DIR/report.md, DIR/report.json and the pictures (DIR/seed-N/*.png). Defaults: paper-size\n"
    "physics cases with SPR 0.5, seeds 1,2,3, the engine's default parameters. --real DIR also\n"
    "registers the shared pancreas case (planning-ct/, cbct-cb07/ and their RTSTRUCT folders) and\n"
    "scores the propagated contours against the expert's CBCT contours; --real-shrink F averages its CBCT\n"
    "over F x F in-plane blocks first (F = 2 makes 512 x 512 slices 256 x 256). --seeds none: the real\n"
    "case only.\n";

  namespace
  {
    [[noreturn]] void Bad(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }
  }

  ReportOptions ParseReportOptions(int argc, char** argv)
  {
    ReportOptions o;
    o.caseOptions = PaperCaseOptions();
    o.caseOptions.model = CbctModel::Physics;
    std::string size = "paper", model = "physics";
    double spr = o.caseOptions.physics.scatterToPrimary;
    for (int i = 0; i < argc; i++)
    {
      o.commandLine += (i ? " " : "") + std::string(argv[i]);
    }
    for (int i = 1; i < argc; i++)
    {
      std::string a = argv[i];
      if (a == "--help" || a == "-h")
      {
        o.help = true;
        return o;
      }
      if (i + 1 >= argc)
      {
        Bad(a + ": needs a value (see --help)");
      }
      std::string v = argv[++i];
      if (a == "--out")
      {
        o.out = v;
      }
      else if (a == "--seeds")
      {
        o.seeds.clear();
        if (v == "none")
        {
          continue;
        }
        std::stringstream in(v);
        std::string part;
        while (std::getline(in, part, ','))
        {
          o.seeds.push_back(static_cast<uint64_t>(cli::ParseInt(a, part, 0)));
        }
      }
      else if (a == "--size")
      {
        if (v != "paper" && v != "small")
        {
          Bad("--size: 'paper' or 'small', got '" + v + "'");
        }
        size = v;
      }
      else if (a == "--model")
      {
        if (v != "physics" && v != "analytic")
        {
          Bad("--model: 'physics' or 'analytic', got '" + v + "'");
        }
        model = v;
      }
      else if (a == "--spr")
      {
        spr = cli::ParseDouble(a, v);
        if (spr < 0)
        {
          Bad("--spr: must be >= 0");
        }
      }
      else if (a == "--device")
      {
        o.params.device = ParseDeviceChoice(v);
      }
      else if (a == "--real")
      {
        o.realCase = v;
      }
      else if (a == "--real-shrink")
      {
        o.realShrink = cli::ParseInt(a, v);
        if (o.realShrink < 1 || o.realShrink > 4)
        {
          Bad("--real-shrink: 1 to 4");
        }
      }
      else if (a == "--threads")
      {
        o.threads = cli::ParseInt(a, v);
      }
      else
      {
        Bad("unknown option " + a + " (see --help)");
      }
    }
    if (o.out.empty())
    {
      Bad("--out DIR is required (see --help)");
    }
    if (o.seeds.empty() && o.realCase.empty())
    {
      Bad("--seeds none leaves nothing to do without --real");
    }
    o.caseOptions = size == "paper" ? PaperCaseOptions() : SmallCaseOptions();
    o.caseOptions.model = model == "physics" ? CbctModel::Physics : CbctModel::Analytic;
    o.caseOptions.physics.scatterToPrimary = spr;
    o.caseOptions.threads = o.threads;
    // The simulated CBCT is padded with this value outside its field of view.
    o.params.cbctPaddingValue = o.caseOptions.paddingValue;
    o.params.Validate();
    return o;
  }
}
