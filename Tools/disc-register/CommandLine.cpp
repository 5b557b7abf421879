#include "CommandLine.h"

#include "Exception.h"
#include "ParamTable.h"
#include "ParameterOptions.h"

#include <functional>
#include <sstream>
#include <vector>

namespace disc
{
  namespace
  {
    [[noreturn]] void Fail(const std::string& message)
    {
      throw Exception(ErrorKind::BadParameter, message);
    }

    // The tool's own options; every registration parameter comes from the parameter table.
    struct Option
    {
      const char* name;
      const char* value;  // nullptr: a flag without value
      const char* help;
      std::function<void(CommandLine&, const std::string& option, const std::string& value)> apply;
    };

    const std::vector<Option>& ToolOptions()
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
        {"--rtstruct", "FILE",
         "the CT's RTSTRUCT, propagated onto the CBCT (--ct and --cbct then DICOM series folders)",
         [](C& c, S, S v) { c.rtstruct = v; }},
        {"--dicom-out", nullptr,
         "also write the REG, the corrected CBCT and the propagated RTSTRUCT as the plugin does, in DIR/dicom",
         [](C& c, S, S) { c.dicomOut = true; }},
        {"--preset", "paper|defaults",
         "every registration parameter from a preset (paper: the method as published); give it first, "
         "the parameter options after it refine it",
         [](C& c, S o, S v) { c.params = cli::PresetParams(o, v); }},
        {"--write-ab", nullptr, "also write the a and b maps of the last iteration",
         [](C& c, S, S) { c.writeAb = true; }},
        {"--quiet", nullptr, "no log or progress on stderr", [](C& c, S, S) { c.quiet = true; }},
        {"--parameter-table", nullptr, "print the parameter table as Markdown (the README's) and exit",
         [](C& c, S, S) { c.parameterTable = true; }},
        {"--help", nullptr, "this text", [](C& c, S, S) { c.help = true; }},
      };
      return options;
    }

    void AddHelpLine(std::ostringstream& text, const std::string& name, const char* value, const std::string& help)
    {
      std::string head = "  " + name + (value ? std::string(" ") + value : "");
      head.resize(std::max<size_t>(head.size() + 1, 34), ' ');
      text << head << help << "\n";
    }
  }

  CommandLine ParseCommandLine(int argc, const char* const argv[])
  {
    CommandLine line;
    for (int i = 1; i < argc; i++)
    {
      const std::string argument = argv[i];
      auto next = [&](const char* placeholder) -> std::string {
        if (i + 1 >= argc)
        {
          Fail(argument + " needs a value (" + placeholder + ")");
        }
        return argv[++i];
      };
      const Option* tool = nullptr;
      for (const auto& option : ToolOptions())
      {
        if (argument == option.name)
        {
          tool = &option;
        }
      }
      if (tool)
      {
        tool->apply(line, argument, tool->value ? next(tool->value) : std::string());
      }
      else if (!cli::ApplyParameterOption(line.params, argument, next))
      {
        Fail("unknown argument \"" + argument + "\" (see --help)");
      }
    }
    if (line.help || line.parameterTable)
    {
      return line;
    }
    if (line.ct.empty() || line.cbct.empty() || line.out.empty())
    {
      Fail("--ct, --cbct and --out are required (see --help)");
    }
#if !DISC_REGISTER_DICOM
    if (line.UsesDicomLayer())
    {
      Fail("--rtstruct and --dicom-out need the DICOM layer (DCMTK), which this build lacks");
    }
#endif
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
    for (const auto& option : ToolOptions())
    {
      AddHelpLine(text, option.name, option.value, option.help);
    }
    text << "\nRegistration parameters (the keys of orthanc.json's \"Parameters\" in brackets):\n";
    const RegistrationParams defaults;
    VisitParameters(defaults, [&](const ParamKey& key, const auto&, const Range&) {
      AddHelpLine(text, key.option, key.value,
                  std::string(key.help) + " (" + key.key + ", default " + ValueText(defaults, key.key) + ")");
    });
    return text.str();
  }
}
