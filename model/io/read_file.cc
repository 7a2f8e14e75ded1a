#include "model/io/read_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "model/io/errors.h"

namespace yawlab {

std::string ReadInputFile(const std::string& path) {
  std::error_code error_code;
  if (std::filesystem::is_directory(path, error_code)) {
    throw InputError(path + ": cannot read file (it is a directory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(path + ": cannot open file (" +
                     std::string(error != 0 ? std::strerror(error) : "unknown error") + ")");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    throw InputError(path + ": cannot read file (" + std::string(std::strerror(errno)) + ")");
  }
  return buffer.str();
}

}  // namespace yawlab
