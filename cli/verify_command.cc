// `yawlab verify`: the sliding-condition gain bounds of an MSMC controller (tuning/verify.h).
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

const VerbSpec kVerifySpec = {
    "verify",
    {"--controller FILE [--vehicle FILE] [--uncertainty FILE|none] [--scenarios FILE,...] "
     "[--samples N] [--seed N] [--margin X] [--fhat-beta controller|truth] [--no-trajectories] "
     "[--out FILE]"},
    "Checks the MSMC's gains against the sliding conditions: K_j > L_fj + D_jj |zeta_dj - "
    "f_hat_j| + eta_j for the sideslip and yaw-rate surfaces (paper eq. 44, the eq. 36 form, K1 "
    "in rad/s, K2 in rad/s^2) and K3 >= F + eta3 for the wheel slip (eq. 62), with the model "
    "error of the true plant (the 8-DOF model on every corner of the uncertainty set) against "
    "the controller's nominal model, along the closed-loop runs of the scenarios and on seeded "
    "random states of the operating envelope. Prints per surface K, K_min, the margin, PASS/FAIL "
    "and the worst case.",
    {{"controller", "FILE", "an MSMC controller file (required)"},
     {"vehicle", "FILE", "replace the scenarios' nominal vehicle (the corners still apply)"},
     {"uncertainty", "FILE|none",
      "corners (default: DATA/uncertainty/paper_corners.json); 'none': each scenario's own "
      "plant"},
     {"scenarios", "FILE,...",
      "scenario files (default: DATA/scenarios/{dlc_gravel,jturn_slippery,jturn_ice_entry}.json)"},
     {"samples", "N", "random envelope states, each on every corner, in [0, 1e7] (default 2000)"},
     {"seed", "N", "seed of the samples (default 1)"},
     {"margin", "X", "eta_j = X * K_j, in [0, 0.49] (default 0.05)"},
     {"fhat-beta", "controller|truth",
      "beta of f_hat: the controller's own (default) or the plant's truth"},
     {"no-trajectories", "", "samples only"},
     {"out", "FILE", "also write the numbers as JSON (atomically)"}},
    "The maxima are estimates of a supremum from the states visited, not bounds; with the "
    "boundary layer the guarantee is convergence to a band of width ~phi, not to S = 0.\n"
    "Exit code: 0 every surface passes, 1 a surface fails, 2 bad usage or input.",
    {{"json", "out"}, {"scenario", "scenarios"}}};

int Verify(const std::vector<std::string>& argv) {
  const Args args(argv, kVerifySpec);
  if (args.help()) {
    std::cout << kVerifySpec.Help();
    return 0;
  }
  if (!args.Has("controller")) throw UsageError("--controller FILE is required");
  const ControllerSpec spec =
      LoadControllerSpec(args.Get("controller", ""), ProvenanceRead::kCheckOnly);
  if (spec.type != "msmc") {
    throw UsageError("--controller: the gain bounds are those of the MSMC; '" + spec.name +
                     "' is of type '" + spec.type + "'");
  }
  const std::string data = DataDir();
  const std::string default_scenarios = data + "/scenarios/dlc_gravel.json," + data +
                                        "/scenarios/jturn_slippery.json," + data +
                                        "/scenarios/jturn_ice_entry.json";
  std::vector<Scenario> scenarios;
  for (const std::string& f : SplitList(args.Get("scenarios", default_scenarios))) {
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
  options.samples = static_cast<int>(args.Integer("samples", options.samples, 0, 10000000));
  options.seed = static_cast<unsigned>(
      args.Integer("seed", options.seed, 0, std::numeric_limits<unsigned>::max()));
  options.margin = args.Number("margin", options.margin, 0.0, 0.49);
  const std::string beta = args.Get("fhat-beta", "controller");
  if (beta != "controller" && beta != "truth") {
    throw UsageError("--fhat-beta: expected 'controller' or 'truth', got '" + beta + "'");
  }
  options.fhat_beta = beta == "truth" ? FhatBeta::kTruth : FhatBeta::kController;
  options.trajectories = !args.Flag("no-trajectories");

  if (args.Has("out")) PrepareOutputFile(args.Get("out", ""));
  const VerifyReport report = VerifyGains(spec, scenarios, uncertainty, options);
  std::cout << VerifyReportText(report);
  if (args.Has("out")) {
    const std::string out = args.Get("out", "");
    WriteFileAtomic(out, VerifyReportToJson(report).dump(2) + "\n");
    std::cout << "wrote " << out << "\n";
  }
  return report.pass ? 0 : 1;
}

}  // namespace yawlab::cli
