// Atomic output files (docs/file-formats.md, "Output files": an interrupted run leaves either the
// old file or the complete new one, never half a file).
#pragma once

#include <cstddef>
#include <string>

namespace yawlab {

// What a write must survive (docs/file-formats.md, "Output files"). Either way no reader ever sees
// half a file, and a process that dies (a crash, Ctrl-C, kill) leaves the old file or the new one.
enum class Durability {
  // ... and so does a crash of the operating system or a power cut: the file and its directory are
  // fsync'ed (a few ms on a disk). For results that cost long to compute (tune, fit, ...).
  kSurvivesOsCrash,
  // No fsync (and a file replaced by exchanging names, which ext4 does not flush as it does a
  // rename over a file): after an OS crash the new file may be empty or missing. For outputs
  // rewritten in milliseconds from their inputs (`yawlab simulate`'s trace.csv and metrics.json).
  kSurvivesProcessCrash,
};

// Writes `content` to `path` atomically: into a temporary file next to it (`path.tmp.<pid>.<n>`),
// then renamed over `path`; with kSurvivesOsCrash the file is fsync'ed before the rename and the
// directory after it (best effort). On any failure (missing or unwritable directory, full disk,
// `path` is a directory) the temporary file is removed, `path` is left as it was, and
// std::runtime_error names the path and the system's reason.
void WriteFileAtomic(const std::string& path, const std::string& content,
                     Durability durability = Durability::kSurvivesOsCrash);

// The same, for content written in pieces (without holding the whole file in memory): the
// constructor creates the temporary file (unnamed, O_TMPFILE, where the file system allows: then
// a process killed before the commit leaves nothing behind), Write appends to it, Commit names it
// `path.tmp.<pid>.<n>` and renames it over `path`. A writer destroyed before its Commit (an
// exception on the way) removes the temporary file and leaves `path` as it was. Every failure
// throws as WriteFileAtomic does.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(std::string path, Durability durability = Durability::kSurvivesOsCrash);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  void Write(const char* data, size_t size);
  void Commit();

 private:
  [[noreturn]] void Fail(int error);  // removes the temporary file and throws

  std::string path_, temp_;
  Durability durability_;
  int fd_ = -1;               // the temporary file, open until Commit
  bool temp_exists_ = false;  // ... and not yet renamed or removed
};

// Creates directory `dir` and its missing parents (mkdir -p). Succeeds if it already exists;
// throws std::runtime_error naming the path and the reason otherwise (e.g. a component is a file).
void EnsureDirectory(const std::string& dir);

// Makes sure a later WriteFileAtomic(path, ...) can succeed before anything long is computed:
// creates the missing parent folders and creates and removes a probe file next to `path`. Throws
// std::runtime_error naming the path and the reason (unwritable folder, `path` is a folder, ...),
// so that a command fails in its first second instead of after an hour of fitting or tuning.
void PrepareOutputFile(const std::string& path);

}  // namespace yawlab
