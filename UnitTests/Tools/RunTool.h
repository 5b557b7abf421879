#pragma once
// disc-register run as a child process: its exit code and what it printed (stdout and stderr).
#include <string>

namespace disc
{
  struct ToolOutcome
  {
    int exitCode = -1;
    std::string output;
  };

  ToolOutcome RunDiscRegister(const std::string& arguments);
}
