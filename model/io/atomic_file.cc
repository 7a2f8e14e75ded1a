#include "model/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <utility>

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

AtomicFileWriter::AtomicFileWriter(std::string path, Durability durability)
    : path_(std::move(path)), durability_(durability) {
  if (path_.empty()) throw std::runtime_error("cannot write a file with an empty path");
  // Unique per process and per call, so concurrent writers never share a temporary file.
  static std::atomic<unsigned long> counter{0};
  temp_ = path_ + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  // An unnamed file in the target's folder where the file system has them: a process killed
  // before the commit leaves nothing behind. Else (or on any error: the named open reports it)
  // the named temporary file.
  fd_ = ::open(DirectoryOf(path_).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
  if (fd_ >= 0) return;
  fd_ = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd_ < 0) Throw("cannot write", path_, errno);
  temp_exists_ = true;
}

AtomicFileWriter::~AtomicFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (temp_exists_) ::unlink(temp_.c_str());
}

void AtomicFileWriter::Fail(int error) {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (temp_exists_) ::unlink(temp_.c_str());
  temp_exists_ = false;
  Throw("cannot write", path_, error);
}

void AtomicFileWriter::Write(const char* data, size_t size) {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::Write after Commit or a failure");
  while (size > 0) {
    const ssize_t written = ::write(fd_, data, size);
    if (written < 0) {
      if (errno == EINTR) continue;
      Fail(errno);
    }
    if (written == 0) Fail(ENOSPC);
    data += written;
    size -= static_cast<size_t>(written);
  }
}

void AtomicFileWriter::Commit() {
  if (fd_ < 0) throw std::logic_error("AtomicFileWriter::Commit twice or after a failure");
  const bool sync = durability_ == Durability::kSurvivesOsCrash;
  if (sync && ::fsync(fd_) != 0) Fail(errno);
  if (!temp_exists_) {  // the unnamed file gets the temporary name (rename cannot take an fd)
    const std::string self = "/proc/self/fd/" + std::to_string(fd_);
    if (::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, temp_.c_str(), AT_SYMLINK_FOLLOW) != 0) {
      Fail(errno);
    }
    temp_exists_ = true;
  }
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) Fail(errno);
  // Without the fsyncs, a regular file is replaced by exchanging the two names (as atomic as a
  // rename) and removing the old file, now under the temporary name. A rename over a file makes
  // ext4 start writing the new one out at once (auto_da_alloc: it spares programs that do not
  // fsync an empty file after an OS crash), 0.5 to 3 ms here; this write is not meant to survive
  // an OS crash. Anything else (no file yet, a folder, a link, no RENAME_EXCHANGE): rename.
  struct stat target;
  if (!sync && ::lstat(path_.c_str(), &target) == 0 && S_ISREG(target.st_mode) &&
      ::renameat2(AT_FDCWD, temp_.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0) {
    ::unlink(temp_.c_str());
  } else if (::rename(temp_.c_str(), path_.c_str()) != 0) {
    Fail(errno);
  }
  temp_exists_ = false;
  if (sync) SyncDirectory(DirectoryOf(path_));
}

void WriteFileAtomic(const std::string& path, const std::string& content, Durability durability) {
  AtomicFileWriter file(path, durability);
  file.Write(content.data(), content.size());
  file.Commit();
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
