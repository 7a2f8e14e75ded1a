// yawlab: the command. Thin: parses the verb and hands over to cli/*_command.cc.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "tuning/parallel_map.h"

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
  if (!yawlab::cli::FindVerb(verb, nullptr, nullptr)) {
    std::cerr << "yawlab: unknown verb '" << verb << "'\n" << kUsage;
    return 2;
  }
  const yawlab::cli::VerbOutcome outcome = yawlab::cli::RunVerb(verb, args);
  if (outcome.error == yawlab::cli::VerbOutcome::Error::kRankFailure) {
    // Rank-specific: printed by every rank that sees it (the others' std::cerr is quiet).
    std::fprintf(stderr, "%s\n", outcome.message.c_str());
  } else if (!outcome.message.empty()) {
    std::cerr << outcome.message << "\n";
  }
  return outcome.exit_code;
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
