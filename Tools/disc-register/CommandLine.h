#pragma once
// The arguments of disc-register: input and output paths, output options, and every field of
// disc::RegistrationParams as the --option the parameter table (ParamTable.h) gives it.
#include "Params.h"

#include <optional>
#include <string>

namespace disc
{
  struct CommandLine
  {
    std::string ct;
    std::string cbct;
    std::string out;
    std::string format = "mha";  // extension of the written volumes: mha, nrrd, nii or nii.gz
    std::optional<std::string> rtstruct;  // the CT's structures, propagated onto the CBCT
    bool dicomOut = false;                // also the REG, corrected CBCT and RTSTRUCT as DICOM
    bool writeAb = false;
    bool quiet = false;
    bool help = false;
    bool parameterTable = false;
    RegistrationParams params;

    // The plugin's DICOM reading and writing instead of ITK's image files.
    bool UsesDicomLayer() const { return rtstruct || dicomOut; }
  };

  // Throws disc::Exception(BadParameter) naming the offending argument.
  CommandLine ParseCommandLine(int argc, const char* const argv[]);

  std::string Usage();
}
