#include "ReportOptions.h"

#include "Exception.h"
#include "NumberOption.h"
#include "ParameterOptions.h"

#include <sstream>

namespace disc
{
  const char* const kReportUsage =
    "usage: disc-report --out DIR [--seeds 1,2,3] [--size paper|small] [--model physics|analytic]\n"
    "                   [--spr X] [--threads N] [--real DIR [--real-shrink F]]\n"
    "                   [--case DIR]... [--peers elastix,plastimatch|none] [--peer-params DIR]\n"
    "                   [--peer-timeout S] [--identity on|off] [--artefact-free on|off]\n"
    "                   [--preset paper|defaults]\n"
    "                   [engine options]\n"
    "Simulates one case per seed, registers each with DISC and with plain demons through the\n"
    "CT-CBCT pipeline (ITK rigid pre-alignment, then the engine), scores both against the truth and\n"
    "writes DIR/report.md, DIR/report.json and the pictures (DIR/seed-N/*.png). Defaults: paper-size\n"
    "physics cases with SPR 0.5, seeds 1,2,3, the engine's default parameters. --real DIR also\n"
    "registers the shared pancreas case (planning-ct/, cbct-cb07/ and their RTSTRUCT folders) and\n"
    "scores the propagated contours against the expert's CBCT contours; --real-shrink F averages its CBCT\n"
    "over F x F in-plane blocks first (F = 2 makes 512 x 512 slices 256 x 256). --seeds none: the real\n"
    "case only. --case DIR (repeatable) scores a case folder written by disc-simulate (e.g. with --ct,\n"
    "a real planning CT as the anatomy) after the seeds; with --case, --seeds defaults to none.\n"
    "--peers: other programs run on every simulated case with their own rigid stage (default\n"
    "elastix,plastimatch; parameter files in --peer-params, default the source tree's TestBed/peers).\n"
    "--identity on: also registers each CBCT to its own artefact-free primary (the truth is the\n"
    "identity) and reports how far the field moves.\n"
    "--artefact-free on: also registers each CT to its case's artefact-free primary CBCT (the same\n"
    "truth) and reports DISC's and demons' field error there: the deformation model's own share of\n"
    "the error; the rest is what the CBCT's artefacts cost.\n"
    "--preset: every engine parameter from a preset (paper: the method as published), before\n"
    "the engine options that refine it.\n"
    "Engine options: every registration parameter under its disc-register option (disc-register\n"
    "--help lists them, e.g. --levels N --sigma S --no-rigid --device cpu).\n";

  namespace
  {
    [[noreturn]] void Bad(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }

    std::vector<std::string> Split(const std::string& text)
    {
      std::vector<std::string> parts;
      std::stringstream in(text);
      std::string part;
      while (std::getline(in, part, ','))
      {
        parts.push_back(part);
      }
      return parts;
    }

    bool OnOff(const std::string& option, const std::string& value)
    {
      if (value != "on" && value != "off")
      {
        Bad(option + ": 'on' or 'off', got '" + value + "'");
      }
      return value == "on";
    }
  }

  ReportOptions ParseReportOptions(int argc, char** argv)
  {
    ReportOptions o;
    o.caseOptions = PaperCaseOptions();
    o.caseOptions.model = CbctModel::Physics;
    std::string size = "paper", model = "physics";
    double spr = o.caseOptions.physics.scatterToPrimary;
    o.peers.parameterFolder = DefaultPeerParameterFolder();
    bool seedsGiven = false;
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
      auto next = [&](const char* placeholder) -> std::string {
        if (i + 1 >= argc)
        {
          Bad(a + ": needs a value (" + std::string(placeholder) + ", see --help)");
        }
        return argv[++i];
      };
      if (cli::ApplyParameterOption(o.params, a, next))
      {
        continue;
      }
      const std::string v = next("a value");
      if (a == "--out")
      {
        o.out = v;
      }
      else if (a == "--seeds")
      {
        seedsGiven = true;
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
      else if (a == "--case")
      {
        o.caseFolders.push_back(v);
      }
      else if (a == "--peers")
      {
        o.peers.names = v == "none" ? std::vector<std::string>() : Split(v);
        for (const auto& name : o.peers.names)
        {
          if (name != "elastix" && name != "plastimatch")
          {
            Bad("--peers: elastix, plastimatch or none, got '" + name + "'");
          }
        }
      }
      else if (a == "--peer-params")
      {
        o.peers.parameterFolder = v;
      }
      else if (a == "--peer-timeout")
      {
        o.peers.timeoutSeconds = cli::ParseInt(a, v, 1);
      }
      else if (a == "--preset")
      {
        o.params = cli::PresetParams(a, v);
      }
      else if (a == "--artefact-free")
      {
        o.artefactFree = OnOff(a, v);
      }
      else if (a == "--identity")
      {
        o.identity = OnOff(a, v);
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
    if (!o.caseFolders.empty() && !seedsGiven)
    {
      o.seeds.clear();
    }
    if (o.seeds.empty() && o.caseFolders.empty() && o.realCase.empty())
    {
      Bad("--seeds none leaves nothing to do without --real");
    }
    o.caseOptions = size == "paper" ? PaperCaseOptions() : SmallCaseOptions();
    o.caseOptions.model = model == "physics" ? CbctModel::Physics : CbctModel::Analytic;
    o.caseOptions.physics.scatterToPrimary = spr;
    o.caseOptions.threads = o.threads;
    o.peers.threads = o.threads;
    // The simulated CBCT is padded with this value outside its field of view.
    o.params.cbctPaddingValue = o.caseOptions.paddingValue;
    o.params.Validate();
    return o;
  }
}
