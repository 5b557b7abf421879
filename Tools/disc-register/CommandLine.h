#pragma once
// The arguments of disc-register: input and output paths, output options, and every field of
// disc::RegistrationParams as the --option the parameter table (ParamTable.h) gives it.
#include "Params.h"

#include <string>

namespace disc
{
  struct CommandLine
  {
    std::string ct;
    std::string cbct;
    std::string out;
    std::string format = "mha";  // extension of the written volumes: mha, nrrd, nii or nii.gz
    bool writeAb = false;
    bool quiet = false;
    bool help = false;
    bool parameterTable = false;
    RegistrationParams params;
  };

  // Throws disc::Exception(BadParameter) naming the offending argument.
  CommandLine ParseCommandLine(int argc, const char* const argv[]);

  std::string Usage();
}
