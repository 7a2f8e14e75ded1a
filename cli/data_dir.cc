#include <cstdlib>
#include <filesystem>

#include "cli/commands.h"

namespace yawlab::cli {

std::string DataDir() {
  const char* env = std::getenv("YAWLAB_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  // An installed command: <prefix>/bin/yawlab and <prefix>/share/yawlab/data.
  std::error_code error;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        (binary.parent_path() / YAWLAB_DATA_DIR_FROM_BINARY).lexically_normal();
    if (std::filesystem::is_directory(installed, error)) return installed.string();
  }
  return YAWLAB_DATA_DIR;  // a build-tree command: the source tree's data
}

}  // namespace yawlab::cli
