#include "ScratchFolder.h"

#include <system_error>
#include <vector>

#include <unistd.h>

namespace disc
{
  namespace
  {
    struct CreatedFolders
    {
      std::vector<std::filesystem::path> paths;

      ~CreatedFolders()
      {
        for (const auto& path : paths)
        {
          std::error_code ignored;
          std::filesystem::remove_all(path, ignored);
        }
      }
    };

    CreatedFolders createdFolders;
  }

  std::filesystem::path ScratchFolderPath(const std::string& prefix)
  {
    const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path);
    createdFolders.paths.push_back(path);
    return path;
  }
}
