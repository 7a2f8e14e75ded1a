#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "validation/comparison.h"

namespace yawlab::cli {

const VerbSpec kCompareSpec = {
    "compare",
    {"[--scenarios FILE,...] [--controllers none|FILE,...] [--vehicle FILE] [--out DIR] "
     "[--no-plots]"},
    "Runs every controller on every scenario and writes, under DIR: "
    "<scenario>/<controller>/{trace.csv,metrics.json}, <scenario>/*.png (all controllers "
    "overlaid), comparison.md, comparison.csv and report.md.",
    Joined({{"scenarios", "FILE,...",
             "scenario files (default: the paper's three, DATA/scenarios/{dlc_gravel,"
             "jturn_slippery,jturn_ice_entry}.json)"},
            {"controllers", "none|FILE,...",
             "controller files and 'none' (default: none, mac_default, msmc_paper, "
             "msmc_paper_tuned, msmc_afs_only, msmc_dyc_only (its ablations) and msmc_default "
             "from DATA/controllers)"},
            {"vehicle", "FILE",
             "replace every scenario's nominal vehicle (plant factors still apply)"},
            {"out", "DIR", "output folder (default: results/compare)"}},
           PlotOptions(/*default_on=*/true)),
    "Exit code: 0 every run completed, 1 a run diverged, 2 bad usage or input.",
    {{"scenario", "scenarios"}}};

int Compare(const std::vector<std::string>& argv) {
  const Args args(argv, kCompareSpec);
  if (args.help()) {
    std::cout << kCompareSpec.Help();
    return 0;
  }
  const std::string data = DataDir();
  const std::string default_scenarios = data + "/scenarios/dlc_gravel.json," + data +
                                        "/scenarios/jturn_slippery.json," + data +
                                        "/scenarios/jturn_ice_entry.json";
  std::string default_controllers = "none";
  for (const char* c : {"mac_default", "msmc_paper", "msmc_paper_tuned", "msmc_afs_only",
                        "msmc_dyc_only", "msmc_default"}) {
    default_controllers += "," + data + "/controllers/" + c + ".json";
  }
  std::vector<Scenario> scenarios;
  for (const std::string& f : SplitList(args.Get("scenarios", default_scenarios))) {
    scenarios.push_back(LoadScenario(f));
  }
  if (args.Has("vehicle")) {
    const std::string file = args.Get("vehicle", "");
    const VehicleParamsd vehicle = LoadVehicle(file);
    for (Scenario& s : scenarios) s = WithVehicle(s, vehicle, file);
  }
  std::vector<ControllerSpec> controllers;
  for (const std::string& c : SplitList(args.Get("controllers", default_controllers))) {
    controllers.push_back(LoadControllerSpec(c, ProvenanceRead::kCheckOnly));
  }
  if (scenarios.empty() || controllers.empty()) {
    throw UsageError("need at least one scenario and one controller");
  }
  const std::string out_dir = args.Get("out", "results/compare");
  std::string command = "yawlab compare";
  for (const std::string& a : argv) command += " " + a;
  const ComparisonResult result =
      RunComparison(scenarios, controllers, out_dir, args.Plots(/*fallback=*/true), command);
  std::cout << ComparisonTable(result);
  for (const std::string& w : result.warnings) std::cerr << "yawlab: warning: " << w << "\n";
  std::cout << "report: " << out_dir << "/report.md (table: " << out_dir << "/comparison.md, .csv; "
            << result.plot_files.size() << " plots)\n";
  for (const ComparisonRun& r : result.runs) {
    if (r.status == RunStatus::kDiverged) return 1;
  }
  return 0;
}

}  // namespace yawlab::cli
