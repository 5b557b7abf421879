#pragma once
// The registration parameters' command-line options, read from the parameter table
// (Engine/ParamTable.h), for every tool that takes them (disc-register, disc-report).
#include "Params.h"

#include <functional>
#include <string>

namespace disc
{
  namespace cli
  {
    // Sets the parameter whose option is `option`; false when no parameter has it. `next` yields
    // the option's value (and throws when there is none); a flag (bool) takes no value and turns
    // its parameter off. Throws Exception(BadParameter) for a malformed value.
    bool ApplyParameterOption(RegistrationParams& params, const std::string& option,
                              const std::function<std::string(const char* placeholder)>& next);

    // --preset NAME: "paper" (PaperParams, the method as published) or "defaults"; every
    // registration parameter is reset, so the preset goes before the options that refine it.
    RegistrationParams PresetParams(const std::string& option, const std::string& name);
  }
}
