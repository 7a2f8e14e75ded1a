// Running the yawlab command from a test. stdout and stderr go to files in a fresh folder of this
// call's own: ctest runs the cases of one test executable as parallel processes, and a fixed
// capture name let one case read another's half-written output (a CI failure that showed NUL
// bytes).
#pragma once

#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace yawlab::test {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct YawlabRun {
  int exit_code;  // -1 when the process did not exit normally
  std::string out, err;
};

// `yawlab ARGS`, run in `cwd` when given (else in the test's working folder), after `launcher`
// when given (e.g. "mpirun -np 2").
inline YawlabRun RunYawlab(const std::string& args, const std::string& cwd = "",
                           const std::string& launcher = "") {
  std::string pattern = ::testing::TempDir() + "yawlab_run_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) {
    ADD_FAILURE() << "cannot make a capture folder from " << pattern;
    return {-1, "", ""};
  }
  const std::string capture(buffer.data());
  const std::string out = capture + "/stdout", err = capture + "/stderr";
  const std::string cd = cwd.empty() ? "" : "cd '" + cwd + "' && ";
  const std::string command = cd + launcher + (launcher.empty() ? "" : " ") + "'" + YAWLAB_BINARY +
                              "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  YawlabRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(out), Slurp(err)};
  std::error_code ignored;
  std::filesystem::remove_all(capture, ignored);
  return run;
}

// A fresh, empty folder TempDir()/yawlab_<name>_<pid> with `data` linked to the repository's, so
// that commands run as the README writes them (relative data/ paths) without writing into the
// source tree. The pid keeps two checkouts' test runs on one machine (same TempDir) out of each
// other's folders: with a fixed name one run removed the other's output mid-write.
inline std::string ScratchWithData(const std::string& name) {
  const std::string dir =
      ::testing::TempDir() + "yawlab_" + name + "_" + std::to_string(::getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::filesystem::create_directory_symlink(std::string(YAWLAB_TEST_DIR) + "/../data",
                                            dir + "/data");
  return dir;
}

using Files = std::map<std::string, std::string>;  // path under the output folder -> bytes

// Runs `yawlab ARGS` in `dir` (after `launcher`, as RunYawlab); expects exit code 0; returns every
// file under dir/OUT and removes OUT.
inline Files RunAndCollect(const std::string& dir, const std::string& args, const std::string& out,
                           std::string* printed = nullptr, const std::string& launcher = "") {
  const YawlabRun run = RunYawlab(args, dir, launcher);
  EXPECT_EQ(run.exit_code, 0) << args << "\n" << run.err;
  if (printed != nullptr) *printed = run.out;
  Files files;
  const std::filesystem::path root = dir + "/" + out;
  if (std::filesystem::is_regular_file(root)) {
    files[out] = Slurp(root.string());
  } else if (std::filesystem::is_directory(root)) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
      if (!entry.is_regular_file()) continue;
      files[std::filesystem::relative(entry.path(), root).string()] = Slurp(entry.path().string());
    }
  }
  std::filesystem::remove_all(root);
  return files;
}

inline std::string Names(const Files& files) {
  std::string names;
  for (const auto& [name, bytes] : files) names += name + " ";
  return names;
}

// The same set of files with the same bytes (a differing file is named, not dumped).
inline void ExpectSameBytes(const Files& a, const Files& b) {
  ASSERT_EQ(Names(a), Names(b));
  for (const auto& [name, bytes] : a) {
    EXPECT_TRUE(bytes == b.at(name)) << name << " differs between the two runs";
  }
}

}  // namespace yawlab::test
