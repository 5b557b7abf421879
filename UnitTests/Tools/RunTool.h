#pragma once
// The project's command-line tools run as child processes: exit code and what they printed
// (stdout and stderr).
#include <string>

namespace disc
{
  struct ToolOutcome
  {
    int exitCode = -1;
    std::string output;
  };

  ToolOutcome RunTool(const std::string& executable, const std::string& arguments);
  ToolOutcome RunDiscRegister(const std::string& arguments);
}
