// Atomic output files (docs/file-formats.md, "Output files": an interrupted run leaves either the
// old file or the complete new one, never half a file).
#pragma once

#include <string>

namespace yawlab {

// Writes `content` to `path` atomically: into a temporary file next to it (`path.tmp.<pid>.<n>`),
// flushed and fsync'ed, then renamed over `path` (and the directory fsync'ed, best effort). On any
// failure (missing or unwritable directory, full disk, `path` is a directory) the temporary file is
// removed, `path` is left as it was, and std::runtime_error names the path and the system's reason.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Creates directory `dir` and its missing parents (mkdir -p). Succeeds if it already exists;
// throws std::runtime_error naming the path and the reason otherwise (e.g. a component is a file).
void EnsureDirectory(const std::string& dir);

// Makes sure a later WriteFileAtomic(path, ...) can succeed before anything long is computed:
// creates the missing parent folders and creates and removes a probe file next to `path`. Throws
// std::runtime_error naming the path and the reason (unwritable folder, `path` is a folder, ...),
// so that a command fails in its first second instead of after an hour of fitting or tuning.
void PrepareOutputFile(const std::string& path);

}  // namespace yawlab
