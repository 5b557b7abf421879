#include "DicomMode.h"

#include "DicomFiles.h"
#include "Exception.h"

#include <filesystem>

namespace fs = std::filesystem;

namespace disc
{
  namespace
  {
    std::vector<std::string> ReadSeriesFolder(const std::string& folder, const std::string& what)
    {
      if (!fs::is_directory(folder))
      {
        throw Exception(ErrorKind::BadInput, "--" + what + " " + folder +
                                               ": DICOM outputs and --rtstruct need DICOM series folders");
      }
      std::vector<std::string> files;
      for (const std::string& path : ListDicomFiles(folder))
      {
        files.push_back(ReadFileBytes(path));
      }
      if (files.empty())
      {
        throw Exception(ErrorKind::BadInput, "--" + what + " " + folder + ": no DICOM file in the folder");
      }
      return files;
    }

    std::string RelativeToFolder(const std::string& path, const std::string& folder)
    {
      return fs::relative(path, folder).string();
    }
  }

  DicomInputs ReadDicomInputs(const std::string& ctFolder, const std::string& cbctFolder,
                              const std::optional<std::string>& structureSetPath)
  {
    DicomInputs inputs;
    inputs.ctFiles = ReadSeriesFolder(ctFolder, "ct");
    inputs.cbctFiles = ReadSeriesFolder(cbctFolder, "cbct");
    if (structureSetPath)
    {
      inputs.structureSetFile = ReadFileBytes(*structureSetPath);
    }
    return inputs;
  }

  std::vector<std::string> WriteDicomOutputs(const DicomOutputs& outputs, const std::string& folder)
  {
    std::vector<std::string> written;
    auto write = [&](const std::vector<DicomInstance>& instances, const std::string& subfolder,
                     const std::string& prefix) {
      for (const std::string& path : WriteInstances(instances, (fs::path(folder) / subfolder).string(), prefix))
      {
        written.push_back(RelativeToFolder(path, folder));
      }
    };
    write({outputs.registration}, "registration", "REG");
    write(outputs.correctedCbct, "corrected-cbct", "CB");
    if (outputs.structureSet)
    {
      write({*outputs.structureSet}, "structures", "RS");
    }
    return written;
  }
}
