// disc-register: CT -> CBCT registration (rigid, then DISC or demons) on image files or DICOM
// series folders. Errors are one line on stderr: exit 2 for bad arguments, 1 for anything else.
#include "CommandLine.h"
#if DISC_REGISTER_DICOM
#include "DicomMode.h"
#endif
#include "Exception.h"
#include "ItkImageIo.h"
#include "ParamTable.h"
#include "RegisterCase.h"
#include "Summary.h"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <unistd.h>

namespace fs = std::filesystem;

namespace disc
{
  namespace
  {
    double SecondsSince(std::chrono::steady_clock::time_point start)
    {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    // Results go to a scratch folder inside DIR first and are moved in only once all of them
    // are written, so a failed run leaves no half-written results.
    class StagingFolder
    {
    public:
      explicit StagingFolder(const fs::path& out) :
        out_(out),
        path_(out / (".disc-register-partial-" + std::to_string(getpid())))
      {
        fs::create_directories(path_);
      }

      ~StagingFolder()
      {
        std::error_code ignored;
        fs::remove_all(path_, ignored);
      }

      std::string File(const std::string& name) const
      {
        return (path_ / name).string();
      }

      void Publish(const std::map<std::string, std::string>& files) const
      {
        for (const auto& entry : files)
        {
          fs::rename(path_ / entry.second, out_ / entry.second);
        }
      }

    private:
      fs::path out_;
      fs::path path_;
    };

    void RefuseWritingIntoInput(const CommandLine& line)
    {
      if (line.dicomOut && fs::exists(fs::path(line.out) / "dicom"))
      {
        throw Exception(ErrorKind::BadParameter, "--out " + line.out + " already holds dicom/ of an earlier run");
      }
      for (const std::string& input : {line.ct, line.cbct})
      {
        std::error_code error;
        if (fs::is_directory(input) && fs::exists(line.out) && fs::equivalent(input, line.out, error))
        {
          throw Exception(ErrorKind::BadParameter, "--out must not be an input folder (" + input + ")");
        }
      }
    }

    int Run(const CommandLine& line)
    {
      const auto start = std::chrono::steady_clock::now();
      RefuseWritingIntoInput(line);
      LogSink log;
      if (!line.quiet)
      {
        log = [](LogLevel level, const std::string& message) {
          std::cerr << (level == LogLevel::Info ? "" : level == LogLevel::Warning ? "warning: " : "error: ")
                    << message << "\n";
        };
      }

      Timings seconds;
      auto step = std::chrono::steady_clock::now();
      Image ctFile;
      Image cbctFile;
      const Image* ct = &ctFile;
      const Image* cbct = &cbctFile;
      const std::vector<Structure>* ctStructures = nullptr;
#if DISC_REGISTER_DICOM
      std::optional<DicomInputs> dicomFiles;
      std::optional<DicomCase> dicomCase;
      if (line.UsesDicomLayer())
      {
        dicomFiles = ReadDicomInputs(line.ct, line.cbct, line.rtstruct);
        seconds.emplace_back("read", SecondsSince(step));
        step = std::chrono::steady_clock::now();
        dicomCase = ReadDicomCase(dicomFiles->ctFiles, dicomFiles->cbctFiles, dicomFiles->structureSetFile);
        seconds.emplace_back(ToString(Stage::Decode), SecondsSince(step));
        ct = &dicomCase->ct.image;
        cbct = &dicomCase->cbct.image;
        ctStructures = dicomCase->structureSet ? &dicomCase->structureSet->structures : nullptr;
      }
      else
#endif
      {
        ctFile = ReadImage(line.ct);
        cbctFile = ReadImage(line.cbct);
        seconds.emplace_back(ToString(Stage::Decode), SecondsSince(step));
      }

      int lastPercent = -1;
      Stage lastStage = Stage::Decode;
      const ProgressPlan plan({Stage::Rigid, Stage::Resample, Stage::Deformable, Stage::Propagation});
      ProgressSink progress;
      if (!line.quiet)
      {
        progress = [&](const Progress& p) {
          const int percent = static_cast<int>(plan.Overall(p) * 100);
          if (p.stage != lastStage || percent >= lastPercent + 5)
          {
            std::cerr << "progress " << percent << "% (" << ToString(p.stage) << ", level " << p.level << ")\n";
            lastPercent = percent;
            lastStage = p.stage;
          }
        };
      }
      CaseInput input;
      input.ct = ct;
      input.cbct = cbct;
      input.ctStructures = ctStructures;
      input.params = line.params;
      input.outputs.warped = false;  // deformed-ct is resampled from the original CT
      input.outputs.maps = line.writeAb;
      const CaseResult result = RegisterCase(input, RunContext(log, progress, nullptr));
      for (const auto& [stage, s] : result.seconds.entries)
      {
        seconds.emplace_back(ToString(stage), s);
      }

      step = std::chrono::steady_clock::now();
      fs::create_directories(line.out);
      StagingFolder staging(line.out);
      const std::string ext = "." + line.format;
      std::map<std::string, std::string> outputs = {
        {"field", "field" + ext},
        {"deformedCt", "deformed-ct" + ext},
        {"correctedCbct", "corrected-cbct" + ext},
        {"validMask", "valid-mask" + ext},
      };
      WriteField(result.CompositeField(), staging.File(outputs["field"]));
      WriteImage(result.deformedCt, staging.File(outputs["deformedCt"]));
      WriteImage(result.registration.correctedFixed, staging.File(outputs["correctedCbct"]));
      WriteMask(result.valid, staging.File(outputs["validMask"]));
      if (line.writeAb)
      {
        outputs["a"] = "a" + ext;
        outputs["b"] = "b" + ext;
        WriteImage(result.registration.a, staging.File(outputs["a"]));
        WriteImage(result.registration.b, staging.File(outputs["b"]));
      }
      seconds.emplace_back("write", SecondsSince(step));
#if DISC_REGISTER_DICOM
      if (line.dicomOut)
      {
        step = std::chrono::steady_clock::now();
        OutputOptions options;
        options.softwareVersions = DISC_REGISTER_VERSION;
        const DicomOutputs encoded = WriteDicomCase(*dicomCase, dicomFiles->cbctFiles, result, line.params.mode, options);
        seconds.emplace_back(ToString(Stage::Encode), SecondsSince(step));
        step = std::chrono::steady_clock::now();
        WriteDicomOutputs(encoded, staging.File("dicom"));
        outputs["dicom"] = "dicom";
        seconds.emplace_back("write dicom", SecondsSince(step));
      }
#endif
      seconds.emplace_back("total", SecondsSince(start));
      outputs["summary"] = "summary.json";
      WriteJson(MakeSummary(line, ct->geometry, cbct->geometry, result, seconds, outputs),
                staging.File(outputs["summary"]));
      staging.Publish(outputs);
      if (!line.quiet)
      {
        std::cerr << "seconds:";
        for (const auto& [name, s] : seconds)
        {
          std::cerr << (&name == &seconds.front().first ? " " : ", ") << name << " " << s;
        }
        std::cerr << "\nresults in " << line.out << "\n";
      }
      return 0;
    }
  }
}

int main(int argc, char* argv[])
{
  disc::SetItkWarningDisplay(false);
  disc::CommandLine line;
  try
  {
    line = disc::ParseCommandLine(argc, argv);
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-register: " << e.what() << "\n";
    return 2;
  }
  if (line.help)
  {
    std::cout << disc::Usage();
    return 0;
  }
  if (line.parameterTable)
  {
    std::cout << disc::ParametersMarkdownTable();
    return 0;
  }
  try
  {
    return disc::Run(line);
  }
  catch (const disc::Exception& e)
  {
    std::cerr << "disc-register: " << e.what() << "\n";
    return e.GetKind() == disc::ErrorKind::BadParameter ? 2 : 1;
  }
  catch (const std::exception& e)
  {
    std::cerr << "disc-register: " << e.what() << "\n";
    return 1;
  }
}
