#include "RunTool.h"

#include <array>
#include <cstdio>

#include <sys/wait.h>

namespace disc
{
  ToolOutcome RunTool(const std::string& executable, const std::string& arguments)
  {
    const std::string command = executable + " " + arguments + " 2>&1";
    ToolOutcome outcome;
    FILE* pipe = popen(command.c_str(), "r");
    std::array<char, 4096> buffer;
    for (size_t n; (n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0;)
    {
      outcome.output.append(buffer.data(), n);
    }
    const int status = pclose(pipe);
    outcome.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return outcome;
  }

  ToolOutcome RunDiscRegister(const std::string& arguments)
  {
    return RunTool(DISC_REGISTER_PATH, arguments);
  }
}
