#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "model/io/errors.h"
#include "tuning/mpi_launcher.h"
#include "tuning/parallel_map.h"  // RankFailure (no MPI symbol: the class is inline)

namespace yawlab::cli {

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

bool IsUsageOrVersion(const std::string& arg) {
  return arg == "--help" || arg == "-h" || arg == "help" || arg == "--version";
}

}  // namespace

bool FindVerbIn(const std::vector<VerbEntry>& table, const std::string& verb,
                VerbFunction* function, const VerbSpec** spec) {
  for (const VerbEntry& e : table) {
    if (verb != e.name) continue;
    if (function != nullptr) *function = e.function;
    if (spec != nullptr) *spec = e.spec;
    return true;
  }
  return false;
}

bool FindLightVerb(const std::string& verb, VerbFunction* function, const VerbSpec** spec) {
  static const std::vector<VerbEntry> kVerbs = {
      {"simulate", Simulate, &kSimulateSpec},
      {"compare", Compare, &kCompareSpec},
  };
  return FindVerbIn(kVerbs, verb, function, spec);
}

bool NeedsVerbsProgram(const std::vector<std::string>& command_line) {
  if (LaunchedByMpi()) return true;
  if (command_line.empty() || IsUsageOrVersion(command_line[0])) return false;
  return !FindLightVerb(command_line[0], nullptr, nullptr);
}

VerbOutcome RunAsVerb(const std::string& verb, const std::function<int()>& body) {
  VerbOutcome out;
  const auto fail = [&](VerbOutcome::Error error, const std::string& message) {
    out.exit_code = 2;
    out.error = error;
    out.message = "yawlab " + verb + ": " + message;
  };
  try {
    out.exit_code = body();
  } catch (const RankFailure& e) {
    fail(VerbOutcome::Error::kRankFailure, e.what());
  } catch (const UsageError& e) {
    fail(VerbOutcome::Error::kBadInput, e.what());
  } catch (const InputError& e) {
    fail(VerbOutcome::Error::kBadInput, e.what());
  } catch (const std::exception& e) {
    fail(VerbOutcome::Error::kOther, std::string("error: ") + e.what());
  }
  return out;
}

int RunCommandLine(const std::vector<std::string>& command_line, FindVerbFunction find) {
  std::vector<std::string> args = command_line;
  if (args.empty() || (IsUsageOrVersion(args[0]) && args[0] != "--version")) {
    std::cout << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "yawlab " << YAWLAB_VERSION << "\n";
    return 0;
  }
  const std::string verb = args[0];
  args.erase(args.begin());
  VerbFunction function = nullptr;
  if (!find(verb, &function, nullptr)) {
    std::cerr << "yawlab: unknown verb '" << verb << "'\n" << kUsage;
    return 2;
  }
  const VerbOutcome outcome = RunAsVerb(verb, [&] { return function(args); });
  if (outcome.error == VerbOutcome::Error::kRankFailure) {
    // Rank-specific: printed by every rank that sees it (the others' std::cerr is quiet).
    fmt::print(stderr, "{}\n", outcome.message);
  } else if (!outcome.message.empty()) {
    std::cerr << outcome.message << "\n";
  }
  return outcome.exit_code;
}

}  // namespace yawlab::cli
