// yawlab: the command. Thin: parses the verb and hands over to cli/*_command.cc.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "model/io/errors.h"
#include "tuning/parallel_map.h"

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

namespace {
const char kUsage[] =
    "yawlab " YAWLAB_VERSION
    ": a workbench for vehicle lateral-stability controllers (AFS + DYC, MIMO sliding mode)\n"
    "usage: yawlab <verb> [options]   (yawlab <verb> --help for each)\n"
    "  simulate   run one scenario, write trace.csv and metrics.json\n"
    "  compare    every controller on every scenario: table, plots, report\n"
    "  fit        fit vehicle/tire parameters to measured traces (Ceres)\n"
    "  tune       search controller gains against the scenario set (NLopt)\n"
    "  verify     check the gains against the sliding-condition bounds\n"
    "  suite      the paper's scenarios and the standard tests, one report\n"
    "  montecarlo failure probabilities over sampled plants, roads and sensors\n";
}  // namespace

namespace {

int Run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "yawlab " << YAWLAB_VERSION << "\n";
    return 0;
  }
  const std::string verb = args[0];
  args.erase(args.begin());
  try {
    if (verb == "simulate") return yawlab::cli::Simulate(args);
    if (verb == "compare") return yawlab::cli::Compare(args);
    if (verb == "fit") return yawlab::cli::Fit(args);
    if (verb == "tune") return yawlab::cli::Tune(args);
    if (verb == "verify") return yawlab::cli::Verify(args);
    if (verb == "suite") return yawlab::cli::Suite(args);
    if (verb == "montecarlo") return yawlab::cli::MonteCarlo(args);
    std::cerr << "yawlab: unknown verb '" << verb << "'\n" << kUsage;
    return 2;
  } catch (const yawlab::RankFailure& e) {
    // Rank-specific: printed by every rank that sees it (the others' stderr is quiet).
    std::fprintf(stderr, "yawlab %s: %s\n", verb.c_str(), e.what());
    return 2;
  } catch (const yawlab::cli::UsageError& e) {
    std::cerr << "yawlab " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const yawlab::InputError& e) {
    std::cerr << "yawlab " << verb << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "yawlab " << verb << ": error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

// Under mpirun every rank runs the command (tuning/parallel_map.h); only rank 0 prints. A rank
// that fails on its own would leave the others waiting in the next collective: a failing command
// ends every rank (MPI_Abort) when there are several.
int main(int argc, char** argv) {
  const yawlab::MpiSession mpi(&argc, &argv);
  if (!yawlab::Ranks::root()) {
    std::cout.setstate(std::ios::badbit);
    std::cerr.setstate(std::ios::badbit);
  }
  const int code = Run(argc, argv);
  if (code == 2) yawlab::AbortOtherRanks(code);
  return code;
}
