#include <cstdio>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "control/simulator.h"
#include "model/io/scenario_io.h"
#include "model/io/vehicle_io.h"
#include "validation/plot.h"
#include "validation/report.h"

namespace yawlab::cli {

namespace {
const char kSimulateHelp[] =
    "usage: yawlab simulate [--scenario FILE] [--controller none] [--vehicle FILE] [--out DIR]\n"
    "                       [--plot]\n"
    "Runs one scenario and writes DIR/trace.csv and DIR/metrics.json (and PNG plots with --plot).\n"
    "  --scenario FILE   scenario JSON (default: DATA/scenarios/jturn_slippery.json)\n"
    "  --controller      'none' (the uncontrolled car)\n"
    "  --vehicle FILE    replace the scenario's nominal vehicle (plant factors still apply)\n"
    "  --out DIR         output folder (default: results/<scenario name>)\n"
    "  --plot            also render PNG plots with gnuplot\n"
    "Exit code: 0 run completed (spun or stopped are results, not errors), 1 diverged, 2 bad\n"
    "usage or input.\n";
}  // namespace

int Simulate(const std::vector<std::string>& argv) {
  const Args args(argv, {"scenario", "controller", "vehicle", "out"}, {"plot"});
  if (args.help()) {
    std::cout << kSimulateHelp;
    return 0;
  }
  Scenario scenario =
      LoadScenario(args.Get("scenario", DataDir() + "/scenarios/jturn_slippery.json"));
  if (args.Has("vehicle")) scenario.vehicle = LoadVehicle(args.Get("vehicle", ""));
  const std::string controller = args.Get("controller", "none");
  if (controller != "none") {
    throw UsageError("--controller '" + controller +
                     "': only 'none' is available until the control stack lands");
  }
  const std::string out_dir = args.Get("out", "results/" + scenario.name);

  const SimulationResult result = Simulate(scenario, nullptr);
  WriteRunOutputs(out_dir, result, scenario);
  std::cout << SummaryText(result, scenario);
  std::cout << "wrote " << out_dir << "/trace.csv, " << out_dir << "/metrics.json\n";
  if (args.Flag("plot")) {
    std::vector<std::string> errors;
    const auto written = RenderStandardPlots({{result.controller_name, out_dir + "/trace.csv"}},
                                             out_dir, scenario.name + ": ",
                                             /*with_coordination=*/false, &errors);
    std::cout << "plots: " << written.size() << " PNG files in " << out_dir << "\n";
    for (const auto& e : errors) std::cerr << "yawlab: warning: " << e << "\n";
  }
  return result.status == RunStatus::kDiverged ? 1 : 0;
}

}  // namespace yawlab::cli
