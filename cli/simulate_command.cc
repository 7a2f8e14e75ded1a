#include <cstdio>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/simulation_run.h"
#include "model/io/atomic_file.h"
#include "sim/io/run_outputs.h"
#include "validation/plot.h"

namespace yawlab::cli {

const VerbSpec kSimulateSpec = {
    "simulate",
    {"[--scenario FILE] [--controller none|FILE] [--vehicle FILE] [--out DIR] [--plots]"},
    "Runs one scenario and writes DIR/trace.csv and DIR/metrics.json (and PNG plots with "
    "--plots).",
    Joined(
        {{"scenario", "FILE", "scenario JSON (default: DATA/scenarios/jturn_slippery.json)"},
         {"controller", "none|FILE",
          "'none' (the uncontrolled car, the default) or a controller file"},
         {"vehicle", "FILE", "replace the scenario's nominal vehicle (plant factors still apply)"},
         {"out", "DIR", "output folder (default: results/<scenario name>)"}},
        PlotOptions(/*default_on=*/false)),
    "Exit code: 0 run completed (spun or stopped are results, not errors), 1 diverged, 2 bad "
    "usage or input.",
    {{"plot", "plots"}}};

int Simulate(const std::vector<std::string>& argv) {
  const Args args(argv, kSimulateSpec);
  if (args.help()) {
    std::cout << kSimulateSpec.Help();
    return 0;
  }
  const bool plots = args.Plots(/*fallback=*/false);  // a usage error before anything runs
  const std::string vehicle = args.Get("vehicle", "");
  SimulationRun run = LoadSimulationFiles(
      args.Get("scenario", DataDir() + "/scenarios/jturn_slippery.json"),
      args.Get("controller", "none"), args.Has("vehicle") ? std::optional(vehicle) : std::nullopt);
  const Scenario& scenario = run.scenario;
  const ControllerSpec& spec = run.controller;
  const SimulationResult& result = run.result;
  const std::string out_dir = args.Get("out", "results/" + scenario.name);
  // The trace goes to trace.csv as it is recorded (sim/io/run_outputs.h TraceCsvWriter); the file
  // appears with the commit, after the run, and metrics.json after it.
  EnsureDirectory(out_dir);
  TraceCsvWriter trace(out_dir + "/trace.csv");
  RunLoadedSimulation(&run, &trace);
  trace.Commit();
  WriteMetricsFile(out_dir, result, scenario);
  std::cout << SummaryText(result, scenario);
  std::cout << "wrote " << out_dir << "/trace.csv, " << out_dir << "/metrics.json\n";
  if (plots) {
    std::vector<std::string> errors;
    const auto written = RenderStandardPlots(
        {{result.controller_name, out_dir + "/trace.csv"}}, out_dir, scenario.name + ": ",
        /*with_coordination=*/spec.type != "none", ScenarioPhasePlane(scenario), &errors);
    std::cout << "plots: " << written.size() << " PNG files in " << out_dir << "\n";
    for (const auto& e : errors) std::cerr << "yawlab: warning: " << e << "\n";
  }
  return result.status == RunStatus::kDiverged ? 1 : 0;
}

}  // namespace yawlab::cli
