#pragma once
// Empty scratch folders for the tests, removed when the test process ends. ctest runs the tests
// side by side, one process each, so every folder name carries the process id.
#include <filesystem>
#include <string>

namespace disc
{
  // temp/<prefix>-<pid>, emptied, not yet created.
  std::filesystem::path ScratchFolderPath(const std::string& prefix);
}
