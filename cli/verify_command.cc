// `yawlab verify`: the sliding-condition gain bounds of an MSMC controller (tuning/verify.h).
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <limits>

#include "cli/args.h"
#include "cli/commands.h"
#include "control/io/controller_io.h"
#include "model/io/atomic_file.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "tuning/verify.h"

namespace yawlab::cli {

namespace {
const char kVerifyHelp[] =
    "usage: yawlab verify --controller FILE [--vehicle FILE] [--uncertainty FILE|none]\n"
    "                     [--scenarios FILE,...] [--samples N] [--seed N] [--margin X]\n"
    "                     [--fhat-beta controller|truth] [--no-trajectories] [--json OUT]\n"
    "Checks the MSMC's gains against the sliding conditions: K_j > L_fj + D_jj |zeta_dj - "
    "f_hat_j|\n"
    "+ eta_j for the sideslip and yaw-rate surfaces (paper eq. 44, the eq. 36 form, K1 in rad/s,\n"
    "K2 in rad/s^2) and K3 >= F + eta3 for the wheel slip (eq. 62), with the model error of the\n"
    "true plant (the 8-DOF model on every corner of the uncertainty set) against the controller's\n"
    "nominal model, along the closed-loop runs of the scenarios and on seeded random states of "
    "the\n"
    "operating envelope. Prints per surface K, K_min, the margin, PASS/FAIL and the worst case.\n"
    "  --controller FILE   an MSMC controller file (required)\n"
    "  --vehicle FILE      replace the scenarios' nominal vehicle (the corners still apply)\n"
    "  --uncertainty FILE  corners (default DATA/uncertainty/paper_corners.json); 'none': each\n"
    "                      scenario's own plant\n"
    "  --scenarios LIST    default: "
    "DATA/scenarios/{dlc_gravel,jturn_slippery,jturn_ice_entry}.json\n"
    "  --samples N         random envelope states, each on every corner (default 2000)\n"
    "  --seed N            seed of the samples (default 1)\n"
    "  --margin X          eta_j = X * K_j (default 0.05, in [0, 0.5))\n"
    "  --fhat-beta         beta of f_hat: the controller's own (default) or the plant's truth\n"
    "  --no-trajectories   samples only\n"
    "  --json OUT          also write the numbers as JSON (atomically)\n"
    "The maxima are estimates of a supremum from the states visited, not bounds; with the\n"
    "boundary layer the guarantee is convergence to a band of width ~phi, not to S = 0.\n"
    "Exit code: 0 every surface passes, 1 a surface fails, 2 bad usage or input.\n";

double ParseNumber(const std::string& option, const std::string& text, double min, double max) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || !(v >= min && v <= max)) {
    throw UsageError("--" + option + ": expected a number in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return v;
}

long ParseInteger(const std::string& option, const std::string& text, long min, long max) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno != 0 || v < min || v > max) {
    throw UsageError("--" + option + ": expected an integer in [" + std::to_string(min) + ", " +
                     std::to_string(max) + "], got '" + text + "'");
  }
  return v;
}
}  // namespace

const VerbOptions kVerifyOptions = {{"controller", "vehicle", "uncertainty", "scenarios",
                                     "scenario", "samples", "seed", "margin", "fhat-beta", "json"},
                                    {"no-trajectories"}};

int Verify(const std::vector<std::string>& argv) {
  const Args args(argv, kVerifyOptions.valued, kVerifyOptions.flags);
  if (args.help()) {
    std::cout << kVerifyHelp;
    return 0;
  }
  if (!args.Has("controller")) throw UsageError("--controller FILE is required");
  const ControllerSpec spec = LoadControllerSpec(args.Get("controller", ""));
  if (spec.type != "msmc") {
    throw UsageError("--controller: the gain bounds are those of the MSMC; '" + spec.name +
                     "' is of type '" + spec.type + "'");
  }
  const std::string data = DataDir();
  const std::string default_scenarios = data + "/scenarios/dlc_gravel.json," + data +
                                        "/scenarios/jturn_slippery.json," + data +
                                        "/scenarios/jturn_ice_entry.json";
  std::vector<Scenario> scenarios;
  for (const std::string& f :
       SplitList(args.Get("scenarios", args.Get("scenario", default_scenarios)))) {
    scenarios.push_back(LoadScenario(f));
  }
  if (scenarios.empty()) throw UsageError("--scenarios: need at least one scenario");
  if (args.Has("vehicle")) {
    const VehicleParamsd vehicle = LoadVehicle(args.Get("vehicle", ""));
    for (Scenario& s : scenarios) s.vehicle = vehicle;
  }
  const std::string uncertainty_file =
      args.Get("uncertainty", data + "/uncertainty/paper_corners.json");
  const UncertaintySet uncertainty =
      uncertainty_file == "none" ? NominalOnly() : LoadUncertaintySet(uncertainty_file);

  VerifyOptions options;
  if (args.Has("samples")) {
    options.samples =
        static_cast<int>(ParseInteger("samples", args.Get("samples", ""), 0, 10000000));
  }
  if (args.Has("seed")) {
    options.seed = static_cast<unsigned>(
        ParseInteger("seed", args.Get("seed", ""), 0, std::numeric_limits<unsigned>::max()));
  }
  if (args.Has("margin")) options.margin = ParseNumber("margin", args.Get("margin", ""), 0.0, 0.49);
  const std::string beta = args.Get("fhat-beta", "controller");
  if (beta != "controller" && beta != "truth") {
    throw UsageError("--fhat-beta: expected 'controller' or 'truth', got '" + beta + "'");
  }
  options.fhat_beta = beta == "truth" ? FhatBeta::kTruth : FhatBeta::kController;
  options.trajectories = !args.Flag("no-trajectories");

  if (args.Has("json")) PrepareOutputFile(args.Get("json", ""));
  const VerifyReport report = VerifyGains(spec, scenarios, uncertainty, options);
  std::cout << VerifyReportText(report);
  if (args.Has("json")) {
    const std::string out = args.Get("json", "");
    WriteFileAtomic(out, VerifyReportToJson(report).dump(2) + "\n");
    std::cout << "wrote " << out << "\n";
  }
  return report.pass ? 0 : 1;
}

}  // namespace yawlab::cli
