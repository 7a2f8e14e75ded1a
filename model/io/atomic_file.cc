#include "model/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace yawlab {
namespace {

[[noreturn]] void Throw(const std::string& what, const std::string& path, int error) {
  throw std::runtime_error(what + " '" + path + "': " + std::strerror(error));
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

// Makes the rename itself durable. Best effort: some file systems refuse fsync on a directory.
void SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content, Durability durability) {
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty path");
  // Unique per process and per call, so concurrent writers never share a temporary file.
  static std::atomic<unsigned long> counter{0};
  const std::string temp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));

  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Throw("cannot write", path, errno);

  // From here on every failure removes the temporary file before throwing.
  auto fail = [&](int error, int open_fd) {
    if (open_fd >= 0) ::close(open_fd);
    ::unlink(temp.c_str());
    Throw("cannot write", path, error);
  };

  const char* data = content.data();
  size_t left = content.size();
  while (left > 0) {
    const ssize_t written = ::write(fd, data, left);
    if (written < 0) {
      if (errno == EINTR) continue;
      fail(errno, fd);
    }
    if (written == 0) fail(ENOSPC, fd);
    data += written;
    left -= static_cast<size_t>(written);
  }
  const bool sync = durability == Durability::kSurvivesOsCrash;
  if (sync && ::fsync(fd) != 0) fail(errno, fd);
  if (::close(fd) != 0) fail(errno, -1);
  if (::rename(temp.c_str(), path.c_str()) != 0) fail(errno, -1);
  if (sync) SyncDirectory(DirectoryOf(path));
}

void EnsureDirectory(const std::string& dir) {
  if (dir.empty()) return;
  size_t position = 0;
  while (position != std::string::npos) {
    position = dir.find('/', position + 1);
    const std::string prefix = dir.substr(0, position);
    if (prefix.empty() || prefix == "/" || prefix.back() == '/') continue;  // "a//b"
    if (::mkdir(prefix.c_str(), 0777) == 0) continue;
    const int error = errno;
    struct stat info;
    if (::stat(prefix.c_str(), &info) == 0) {
      if (S_ISDIR(info.st_mode)) continue;  // it was there already
      throw std::runtime_error("cannot create directory '" + dir + "': '" + prefix +
                               "' exists and is not a directory");
    }
    throw std::runtime_error("cannot create directory '" + dir + "' (at '" + prefix +
                             "'): " + std::strerror(error));
  }
}

void PrepareOutputFile(const std::string& path) {
  if (path.empty()) throw std::runtime_error("cannot write a file with an empty path");
  if (path.back() == '/')
    throw std::runtime_error("cannot write '" + path + "': it names a folder");
  struct stat info;
  if (::stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) {
    throw std::runtime_error("cannot write '" + path + "': it is a folder");
  }
  EnsureDirectory(DirectoryOf(path));
  const std::string probe = path + ".probe." + std::to_string(::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) Throw("cannot write", path, errno);
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace yawlab
