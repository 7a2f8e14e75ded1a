// `yawlab suite`: the paper's scenarios and the standard tests for one controller and for the
// uncontrolled car, one Markdown report (validation/suite.h).
#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "validation/suite.h"

namespace yawlab::cli {

const VerbSpec kSuiteSpec = {
    "suite",
    {"[--controller FILE|none] [--vehicle FILE] [--base FILE] [--driver lq_preview|preview] "
     "[--jobs N] [--out DIR] [--no-plots]"},
    "Runs, for the controller and for the uncontrolled car (none): the paper's three scenarios "
    "(as `yawlab compare`), FMVSS 126 sine with dwell (slowly increasing steer for A, then the "
    "amplitude series both ways), ISO 3888-1 and ISO 3888-2 (highest entry speed passed on "
    "mu = 1.0 and 0.6), ISO 7401 step steer and the ISO 4138 understeer gradient. Writes "
    "DIR/report.md (every table, the PNG plots linked, the command that reproduces it) with the "
    "CSV tables and traces under DIR/{paper,fmvss126,iso3888,iso7401}.",
    Joined(
        {{"controller", "FILE|none",
          "the controller (default: DATA/controllers/msmc_default.json)"},
         {"vehicle", "FILE",
          "replace the nominal vehicle of every scenario and standard test (their plant factors "
          "still apply)"},
         {"base", "FILE",
          "vehicle, plant and road of the standard tests (default: "
          "DATA/scenarios/standard/base_80kmh_mu1.json)"},
         {"driver", "lq_preview|preview",
          "who drives ISO 3888: lq_preview (the default: the LQ preview tracker on the smoothest "
          "line) or preview (the single-point preview driver on the lane-centre line)"},
         {"jobs", "N",
          "threads, in [1, 256] (default: the hardware threads); the output is the same whatever "
          "--jobs"},
         {"out", "DIR", "output folder (default: results/suite)"}},
        PlotOptions(/*default_on=*/true)),
    "Exit code: 0 when the report is written (whatever the verdicts), 1 if a run diverged, 2 bad "
    "usage or input.",
    {}};

int Suite(const std::vector<std::string>& argv) {
  const Args args(argv, kSuiteSpec);
  if (args.help()) {
    std::cout << kSuiteSpec.Help();
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  SuiteOptions options;
  options.data_dir = DataDir();
  options.controller = args.Get("controller", options.data_dir + "/controllers/msmc_default.json");
  options.out_dir = args.Get("out", "results/suite");
  while (options.out_dir.size() > 1 && options.out_dir.back() == '/') options.out_dir.pop_back();
  options.base_scenario = args.Get("base", "");
  options.vehicle_file = args.Get("vehicle", "");
  options.plots = args.Plots(/*fallback=*/true);
  const std::string driver = args.Get("driver", "lq_preview");
  LaneChangeDriver driver_kind;
  if (!ParseLaneChangeDriver(driver, &driver_kind)) {
    throw UsageError("--driver needs preview or lq_preview, got '" + driver + "'");
  }
  options.lane_change.UseDriver(driver_kind);
  if (args.Has("jobs")) options.jobs = static_cast<int>(args.Integer("jobs", 0, 1, 256));
  // The command that reproduces the report: every option that changes it, none that does not
  // (--jobs changes nothing in the output, so it is left out and the bytes stay the same).
  options.command_line =
      "./build/cli/yawlab suite --controller " + options.controller + " --out " + options.out_dir;
  if (!options.base_scenario.empty()) options.command_line += " --base " + options.base_scenario;
  if (!options.vehicle_file.empty()) options.command_line += " --vehicle " + options.vehicle_file;
  if (driver_kind != LaneChangeDriver::kLqPreview) options.command_line += " --driver " + driver;
  if (!options.plots) options.command_line += " --no-plots";

  const SuiteResult result = RunSuite(options);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << SuiteSummary(result, options);
  for (const std::string& w : result.warnings) std::cerr << "yawlab: warning: " << w << "\n";
  std::cout << fmt::format("report: {}/report.md ({} files); wall time {:.1f} s\n", options.out_dir,
                           result.files.size(), wall_s);
  return result.any_diverged ? 1 : 0;
}

}  // namespace yawlab::cli
