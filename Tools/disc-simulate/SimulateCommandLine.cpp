#include "SimulateCommandLine.h"

#include "Exception.h"
#include "NumberOption.h"

#include <sstream>

namespace disc
{
  namespace
  {
    using cli::ParseDouble;
    using cli::ParseInt;

    [[noreturn]] void Bad(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }

    Vec3 Triple(const std::string& option, const std::string& text)
    {
      Vec3 v{};
      std::stringstream in(text);
      std::string part;
      int n = 0;
      while (std::getline(in, part, ','))
      {
        if (n == 3)
        {
          Bad(option + ": needs three comma-separated numbers, got '" + text + "'");
        }
        v[n++] = ParseDouble(option, part);
      }
      if (n != 3)
      {
        Bad(option + ": needs three comma-separated numbers, got '" + text + "'");
      }
      return v;
    }
  }

  std::string SimulateUsage()
  {
    return "usage: disc-simulate --out DIR [options]\n"
           "Writes a synthetic head-and-neck CT/CBCT case with known truth: ct, cbct, cbct-primary,\n"
           "cbct-fov, truth-field (pull, LPS mm, CBCT grid -> CT), ct-labels, cbct-labels (.mha),\n"
           "case.json and, when built with DICOM, dicom/{ct,cbct,rtstruct}. DIR must not exist.\n"
           "  --seed N              phantom, deformation and noise (default 1)\n"
           "  --ct PATH             a real planning CT (image file or DICOM folder) as the anatomy instead\n"
           "                        of the phantom: no organ shrinkage, the body as the only structure\n"
           "  --size paper|small    CBCT 256x256x68 (default) or the unit-test size 64x64x24\n"
           "  --model physics|analytic  CBCT by cone-beam simulation + FDK (default) or bias fields\n"
           "  --spr X               scatter-to-primary ratio (physics, default 0.5)\n"
           "  --photons N           unattenuated photons per panel pixel (physics, default 40000)\n"
           "  --views N             projections (physics, default 360 / 90 small)\n"
           "  --fan full|half       full fan or half fan with the panel offset 148 mm (default full)\n"
           "  --arc DEG             scan arc: 360 (default) or a short scan >= 180 + fan angle\n"
           "  --deformation MM      largest component of the random smooth field (default 3)\n"
           "  --tumour-shrink F     share of the tumour radius lost (default 0.2)\n"
           "  --flexion DEG         head flexion (default 3)\n"
           "  --rigid X,Y,Z         set-up translation, mm (default 6,-4,3)\n"
           "  --rotation X,Y,Z      set-up rotation, degrees (default 1,-0.8,1.5)\n"
           "  --ct-on-cbct-grid     CT on the CBCT grid with no set-up offset (engine benchmarks)\n"
           "  --shared-frame        the CBCT series shares the CT's Frame of Reference UID\n"
           "  --no-dicom            volumes only\n"
           "  --threads N           worker threads (default: all cores)\n"
           "  --quiet               no progress on stderr\n";
  }

  SimulateCommandLine ParseSimulateCommandLine(const std::vector<std::string>& arguments)
  {
    SimulateCommandLine line;
    line.options = PaperCaseOptions();
    line.options.model = CbctModel::Physics;
    // Values of the options that depend on --size are applied after it is known.
    std::vector<std::pair<std::string, std::string>> valued;
    for (size_t i = 0; i < arguments.size(); i++)
    {
      const std::string& a = arguments[i];
      if (a == "--help" || a == "-h")
      {
        line.help = true;
      }
      else if (a == "--ct-on-cbct-grid")
      {
        line.options.ctOnCbctGrid = true;
      }
      else if (a == "--shared-frame")
      {
        line.sharedFrameOfReference = true;
      }
      else if (a == "--no-dicom")
      {
        line.dicom = false;
      }
      else if (a == "--quiet")
      {
        line.quiet = true;
      }
      else if (a.rfind("--", 0) == 0)
      {
        if (i + 1 >= arguments.size())
        {
          Bad(a + ": needs a value");
        }
        valued.emplace_back(a.substr(2), arguments[++i]);
      }
      else
      {
        Bad("unexpected argument '" + a + "' (see --help)");
      }
    }
    for (const auto& [name, value] : valued)
    {
      if (name == "size")
      {
        if (value != "paper" && value != "small")
        {
          Bad("--size: 'paper' or 'small', got '" + value + "'");
        }
        bool ctOnCbct = line.options.ctOnCbctGrid;
        line.options = value == "paper" ? PaperCaseOptions() : SmallCaseOptions();
        line.options.model = CbctModel::Physics;
        line.options.ctOnCbctGrid = ctOnCbct;
      }
    }
    CaseOptions& o = line.options;
    for (const auto& [name, value] : valued)
    {
      if (name == "size")
      {
        continue;
      }
      const std::string option = "--" + name;
      if (name == "out")
      {
        line.out = value;
      }
      else if (name == "ct")
      {
        line.anatomyCt = value;
      }
      else if (name == "seed")
      {
        o.seed = static_cast<uint64_t>(ParseInt(option, value, 0));
      }
      else if (name == "model")
      {
        if (value != "physics" && value != "analytic")
        {
          Bad("--model: 'physics' or 'analytic', got '" + value + "'");
        }
        o.model = value == "physics" ? CbctModel::Physics : CbctModel::Analytic;
      }
      else if (name == "spr")
      {
        o.physics.scatterToPrimary = ParseDouble(option, value);
        if (o.physics.scatterToPrimary < 0)
        {
          Bad("--spr: must be >= 0");
        }
      }
      else if (name == "photons")
      {
        o.physics.photonsPerPixel = ParseDouble(option, value);
        if (!(o.physics.photonsPerPixel >= 1))
        {
          Bad("--photons: must be >= 1");
        }
      }
      else if (name == "views")
      {
        o.physics.geometry.views = ParseInt(option, value, 8);
      }
      else if (name == "fan")
      {
        if (value != "full" && value != "half")
        {
          Bad("--fan: 'full' or 'half', got '" + value + "'");
        }
        o.physics.geometry.panelOffsetMm = value == "half" ? ConeBeamGeometry::HalfFan().panelOffsetMm : 0;
      }
      else if (name == "arc")
      {
        o.physics.geometry.arcDegrees = ParseDouble(option, value);
      }
      else if (name == "deformation")
      {
        o.deformation.randomAmplitudeMm = ParseDouble(option, value);
      }
      else if (name == "tumour-shrink")
      {
        o.deformation.tumourShrink = ParseDouble(option, value);
        if (o.deformation.tumourShrink < 0 || o.deformation.tumourShrink >= 0.9)
        {
          Bad("--tumour-shrink: must be in [0, 0.9)");
        }
      }
      else if (name == "flexion")
      {
        o.deformation.flexionDegrees = ParseDouble(option, value);
      }
      else if (name == "rigid")
      {
        o.rigidTranslationMm = Triple(option, value);
      }
      else if (name == "rotation")
      {
        o.rigidRotationDegrees = Triple(option, value);
      }
      else if (name == "threads")
      {
        o.threads = ParseInt(option, value, 0);
      }
      else
      {
        Bad("unknown option " + option + " (see --help)");
      }
    }
    if (!line.help && line.out.empty())
    {
      Bad("--out DIR is required (see --help)");
    }
    if (o.model == CbctModel::Physics)
    {
      o.physics.geometry.Validate();
    }
    return line;
  }
}
