#include "CommandLine.h"

#include "Exception.h"
#include "NumberOption.h"

#include <functional>
#include <sstream>
#include <vector>

namespace disc
{
  namespace
  {
    using cli::ParseDouble;
    using cli::ParseInt;

    [[noreturn]] void Fail(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }

    // "r" for all three axes or "rx,ry,rz".
    std::array<int, 3> ToTriplet(const std::string& option, const std::string& text)
    {
      std::vector<std::string> parts;
      std::stringstream stream(text);
      for (std::string part; std::getline(stream, part, ',');)
      {
        parts.push_back(part);
      }
      if (parts.size() == 1)
      {
        const int r = ParseInt(option, parts[0]);
        return {{r, r, r}};
      }
      if (parts.size() != 3)
      {
        Fail(option + " expects r or rx,ry,rz, not \"" + text + "\"");
      }
      return {{ParseInt(option, parts[0]), ParseInt(option, parts[1]), ParseInt(option, parts[2])}};
    }

    struct Option
    {
      const char* name;
      const char* value;  // nullptr: a flag without value
      const char* help;
      std::function<void(CommandLine&, const std::string& option, const std::string& value)> apply;
    };

    const std::vector<Option>& Options()
    {
      using C = CommandLine;
      using S = const std::string&;
      static const std::vector<Option> options = {
        {"--ct", "PATH", "planning CT: image file or DICOM series folder (required)",
         [](C& c, S, S v) { c.ct = v; }},
        {"--cbct", "PATH", "CBCT: image file or DICOM series folder (required)",
         [](C& c, S, S v) { c.cbct = v; }},
        {"--out", "DIR", "output folder, created if missing (required)", [](C& c, S, S v) { c.out = v; }},
        {"--format", "EXT", "file type of the outputs: mha (default), nrrd, nii, nii.gz",
         [](C& c, S o, S v) {
           if (v != "mha" && v != "nrrd" && v != "nii" && v != "nii.gz")
           {
             Fail(o + " must be mha, nrrd, nii or nii.gz, not \"" + v + "\"");
           }
           c.format = v;
         }},
        {"--write-ab", nullptr, "also write the a and b maps of the last iteration",
         [](C& c, S, S) { c.writeAb = true; }},
        {"--quiet", nullptr, "no log or progress on stderr", [](C& c, S, S) { c.quiet = true; }},
        {"--mode", "disc|demons", "DISC (default) or plain double-force demons",
         [](C& c, S, S v) { c.params.mode = ParseMode(v); }},
        {"--force", "double|passive|active", "demons force (default double)",
         [](C& c, S, S v) { c.params.force = ParseForceType(v); }},
        {"--device", "auto|cpu|cuda", "back end (default auto: CUDA when usable)",
         [](C& c, S, S v) { c.params.device = ParseDeviceChoice(v); }},
        {"--levels", "N", "pyramid levels (default 2)", [](C& c, S o, S v) { c.params.levels = ParseInt(o, v); }},
        {"--max-iterations", "N", "maximum iterations per level (default 300)",
         [](C& c, S o, S v) { c.params.maxIterationsPerLevel = ParseInt(o, v); }},
        {"--stop-epsilon", "E", "stop when l(k-window) - l(k) <= E (default 1e-4)",
         [](C& c, S o, S v) { c.params.stopEpsilon = ParseDouble(o, v); }},
        {"--stop-window", "N", "window of the stopping rule (default 10)",
         [](C& c, S o, S v) { c.params.stopWindow = ParseInt(o, v); }},
        {"--sigma", "S", "Gaussian field smoothing, voxels (default 3)",
         [](C& c, S o, S v) { c.params.smoothingSigma = ParseDouble(o, v); }},
        {"--diff-threshold", "HU", "no demons force where |Im - Is| is below this (default 1)",
         [](C& c, S o, S v) { c.params.intensityDifferenceThreshold = ParseDouble(o, v); }},
        {"--no-global-shift", nullptr, "skip the global mean HU shift of the CBCT",
         [](C& c, S, S) { c.params.globalShift = false; }},
        {"--patch-radius", "R|RX,RY,RZ", "half-size of the a,b patch (default 1: 3x3x3)",
         [](C& c, S o, S v) { c.params.patchRadius = ToTriplet(o, v); }},
        {"--fill-radius", "R|RX,RY,RZ", "half-size of the fill neighbourhood (default 3,3,1: 7x7x3)",
         [](C& c, S o, S v) { c.params.fillRadius = ToTriplet(o, v); }},
        {"--fill-h", "H", "h of the fill weights, HU (default 100)",
         [](C& c, S o, S v) { c.params.fillH = ParseDouble(o, v); }},
        {"--hu0", "HU", "mask threshold |Im - Is| (default max(2 dHU, hu0-floor))",
         [](C& c, S o, S v) { c.params.hu0 = ParseDouble(o, v); }},
        {"--hu0-floor", "HU", "lowest derived HU0 (default 50)",
         [](C& c, S o, S v) { c.params.hu0Floor = ParseDouble(o, v); }},
        {"--a-min", "A", "lowest accepted a (default a-min-factor x median a)",
         [](C& c, S o, S v) { c.params.aMin = ParseDouble(o, v); }},
        {"--a-max", "A", "highest accepted a (default a-max-factor x median a)",
         [](C& c, S o, S v) { c.params.aMax = ParseDouble(o, v); }},
        {"--a-min-factor", "F", "a_min / median(a) (default 0.5)",
         [](C& c, S o, S v) { c.params.aMinFactor = ParseDouble(o, v); }},
        {"--a-max-factor", "F", "a_max / median(a) (default 1.5)",
         [](C& c, S o, S v) { c.params.aMaxFactor = ParseDouble(o, v); }},
        {"--cbct-padding", "V", "CBCT value outside its field of view (default: its minimum)",
         [](C& c, S o, S v) { c.params.cbctPaddingValue = ParseDouble(o, v); }},
        {"--no-rigid", nullptr, "skip the rigid pre-alignment (images already aligned)",
         [](C& c, S, S) { c.params.rigid.enabled = false; }},
        {"--rigid-levels", "N", "rigid resolution levels (default 3)",
         [](C& c, S o, S v) { c.params.rigid.levels = ParseInt(o, v); }},
        {"--rigid-iterations", "N", "rigid iterations per level (default 200)",
         [](C& c, S o, S v) { c.params.rigid.iterationsPerLevel = ParseInt(o, v); }},
        {"--rigid-sampling", "F", "share of voxels sampled by the metric (default 0.05)",
         [](C& c, S o, S v) { c.params.rigid.samplingFraction = ParseDouble(o, v); }},
        {"--rigid-bins", "N", "Mattes MI histogram bins (default 50)",
         [](C& c, S o, S v) { c.params.rigid.histogramBins = ParseInt(o, v); }},
        {"--help", nullptr, "this text", [](C& c, S, S) { c.help = true; }},
      };
      return options;
    }
  }

  CommandLine ParseCommandLine(int argc, const char* const argv[])
  {
    CommandLine line;
    for (int i = 1; i < argc; i++)
    {
      const std::string argument = argv[i];
      const Option* match = nullptr;
      for (const auto& option : Options())
      {
        if (argument == option.name)
        {
          match = &option;
        }
      }
      if (!match)
      {
        Fail("unknown argument \"" + argument + "\" (see --help)");
      }
      std::string value;
      if (match->value)
      {
        if (i + 1 >= argc)
        {
          Fail(argument + " needs a value (" + match->value + ")");
        }
        value = argv[++i];
      }
      match->apply(line, argument, value);
    }
    if (line.help)
    {
      return line;
    }
    if (line.ct.empty() || line.cbct.empty() || line.out.empty())
    {
      Fail("--ct, --cbct and --out are required (see --help)");
    }
    line.params.Validate();
    return line;
  }

  std::string Usage()
  {
    std::ostringstream text;
    text << "Usage: disc-register --ct CT --cbct CBCT --out DIR [options]\n"
         << "Registers the planning CT to the CBCT (rigid, then DISC or demons) and writes, in DIR:\n"
         << "field, deformed-ct, corrected-cbct, valid-mask (and a, b) volumes and summary.json.\n"
         << "The field maps each CBCT voxel x to the CT point x + v(x) (LPS mm, ITK convention).\n\n";
    for (const auto& option : Options())
    {
      std::string head = std::string("  ") + option.name + (option.value ? std::string(" ") + option.value : "");
      head.resize(std::max<size_t>(head.size() + 1, 34), ' ');
      text << head << option.help << "\n";
    }
    return text.str();
  }
}
