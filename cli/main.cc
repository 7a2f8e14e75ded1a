// yawlab: the command. Runs the light verbs (cli/commands.h) itself, and hands every other command
// line to the verbs module, loaded only then, so that `yawlab simulate` loads no MPI, Ceres or
// NLopt library.
#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

#include "cli/commands.h"

namespace {

// The verbs module: beside the binary (a build tree), else where it is installed relative to it.
std::string VerbsModulePath() {
  std::error_code error;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return YAWLAB_VERBS_MODULE;  // the dynamic loader's search path
  const std::filesystem::path beside = binary.parent_path() / YAWLAB_VERBS_MODULE;
  if (std::filesystem::exists(beside, error)) return beside.string();
  return (binary.parent_path() / YAWLAB_VERBS_MODULE_FROM_BINARY / YAWLAB_VERBS_MODULE)
      .lexically_normal()
      .string();
}

int RunInVerbsModule(int argc, char** argv) {
  const std::string path = VerbsModulePath();
  // RTLD_GLOBAL, as if linked: the plugins Open MPI loads later look its symbols up globally.
  void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  const auto entry =
      module == nullptr
          ? nullptr
          : reinterpret_cast<int (*)(int, char**)>(dlsym(module, "yawlab_verbs_main"));
  if (entry == nullptr) {
    fmt::print(stderr, "yawlab: cannot load the verbs module {}: {}\n", path, dlerror());
    return 2;
  }
  return entry(argc, argv);  // the module stays loaded until the process ends
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (yawlab::cli::NeedsVerbsModule(args)) return RunInVerbsModule(argc, argv);
  return yawlab::cli::RunCommandLine(args, yawlab::cli::FindLightVerb);
}
