// yawlab: the command. Runs the light verbs (cli/commands.h) itself, and replaces itself (exec)
// by the program yawlab-verbs for every other command line, so that `yawlab simulate` loads no
// MPI, Ceres or NLopt library, and, linked statically, no library at all.
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"

namespace {

// The verbs program: beside the command (a build tree), else where it is installed relative to it.
std::string VerbsProgramPath() {
  std::error_code error;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return YAWLAB_VERBS_PROGRAM;  // the search path
  const std::filesystem::path beside = binary.parent_path() / YAWLAB_VERBS_PROGRAM;
  if (std::filesystem::exists(beside, error)) return beside.string();
  return (binary.parent_path() / YAWLAB_VERBS_PROGRAM_FROM_BINARY / YAWLAB_VERBS_PROGRAM)
      .lexically_normal()
      .string();
}

// The same arguments, argv[0] included (the verbs name the command as the user typed it), and the
// same environment (an MPI launcher's variables); returns only if the program cannot be run.
int RunVerbsProgram(char** argv) {
  const std::string path = VerbsProgramPath();
  std::fflush(nullptr);
  ::execvp(path.c_str(), argv);
  fmt::print(stderr, "yawlab: cannot run the verbs program {}: {}\n", path, std::strerror(errno));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (yawlab::cli::NeedsVerbsProgram(args)) return RunVerbsProgram(argv);
  return yawlab::cli::RunCommandLine(args, yawlab::cli::FindLightVerb);
}
