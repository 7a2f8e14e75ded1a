#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "model/io/vehicle_io.h"
#include "sim/io/scenario_io.h"
#include "validation/comparison.h"

namespace yawlab::cli {

namespace {
const char kCompareHelp[] =
    "usage: yawlab compare [--scenario FILE[,FILE...]] [--controllers none,FILE,...] [--out DIR]\n"
    "                      [--vehicle FILE] [--no-plots]\n"
    "Runs every controller on every scenario and writes, under DIR (default results/compare):\n"
    "<scenario>/<controller>/{trace.csv,metrics.json}, <scenario>/*.png (all controllers\n"
    "overlaid), comparison.md, comparison.csv and report.md.\n"
    "Defaults: the paper's three scenarios; none, mac_default, msmc_paper, msmc_paper_tuned,\n"
    "msmc_afs_only, msmc_dyc_only (its ablations) and msmc_default from DATA/controllers.\n"
    "--vehicle FILE replaces every scenario's nominal vehicle (plant factors still apply).\n";
}  // namespace

const VerbOptions kCompareOptions = {{"scenario", "scenarios", "controllers", "out", "vehicle"},
                                     {"no-plots"}};

int Compare(const std::vector<std::string>& argv) {
  const Args args(argv, kCompareOptions.valued, kCompareOptions.flags);
  if (args.help()) {
    std::cout << kCompareHelp;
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
  for (const std::string& f :
       SplitList(args.Get("scenario", args.Get("scenarios", default_scenarios)))) {
    scenarios.push_back(LoadScenario(f));
  }
  if (args.Has("vehicle")) {
    const std::string file = args.Get("vehicle", "");
    const VehicleParamsd vehicle = LoadVehicle(file);
    for (Scenario& s : scenarios) s = WithVehicle(s, vehicle, file);
  }
  std::vector<ControllerSpec> controllers;
  for (const std::string& c : SplitList(args.Get("controllers", default_controllers))) {
    controllers.push_back(LoadControllerSpec(c));
  }
  if (scenarios.empty() || controllers.empty()) {
    throw UsageError("need at least one scenario and one controller");
  }
  const std::string out_dir = args.Get("out", "results/compare");
  std::string command = "yawlab compare";
  for (const std::string& a : argv) command += " " + a;
  const ComparisonResult result =
      RunComparison(scenarios, controllers, out_dir, !args.Flag("no-plots"), command);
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
