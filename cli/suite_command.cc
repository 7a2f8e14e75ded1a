// `yawlab suite`: the paper's scenarios and the standard tests for one controller and for the
// uncontrolled car, one Markdown report (validation/suite.h).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "cli/args.h"
#include "cli/commands.h"
#include "validation/suite.h"

namespace yawlab::cli {

namespace {
const char kSuiteHelp[] =
    "usage: yawlab suite [--controller FILE|none] [--out DIR] [--base FILE] [--jobs N]\n"
    "                    [--vehicle FILE] [--driver lq_preview|preview] [--no-plots]\n"
    "Runs, for the controller and for the uncontrolled car (none): the paper's three scenarios\n"
    "(as `yawlab compare`), FMVSS 126 sine with dwell (slowly increasing steer for A, then the\n"
    "amplitude series both ways), ISO 3888-1 and ISO 3888-2 (highest entry speed passed on\n"
    "mu = 1.0 and 0.6, LQ preview driver), ISO 7401 step steer and the ISO 4138 understeer "
    "gradient.\n"
    "Writes DIR/report.md (every table, the PNG plots linked, the command that reproduces it)\n"
    "with the CSV tables and traces under DIR/{paper,fmvss126,iso3888,iso7401}.\n"
    "Defaults: --controller DATA/controllers/msmc_default.json, --out results/suite,\n"
    "--base DATA/scenarios/standard/base_80kmh_mu1.json (vehicle, plant, road of the standard\n"
    "tests), --jobs = the number of hardware threads. The output is the same whatever --jobs.\n"
    "--vehicle FILE replaces the nominal vehicle of every scenario and standard test (their\n"
    "plant factors still apply).\n"
    "--driver: who drives ISO 3888: lq_preview (the default: the LQ preview tracker on the\n"
    "smoothest line) or preview (the single-point preview driver on the lane-centre line).\n"
    "Exit status: 0 when the report is written (whatever the verdicts), 1 if a run diverged,\n"
    "2 on bad usage or input.\n";
}  // namespace

const VerbOptions kSuiteOptions = {{"controller", "out", "base", "jobs", "vehicle", "driver"},
                                   {"no-plots"}};

int Suite(const std::vector<std::string>& argv) {
  const Args args(argv, kSuiteOptions.valued, kSuiteOptions.flags);
  if (args.help()) {
    std::cout << kSuiteHelp;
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
  options.plots = !args.Flag("no-plots");
  const std::string driver = args.Get("driver", "lq_preview");
  LaneChangeDriver driver_kind;
  if (!ParseLaneChangeDriver(driver, &driver_kind)) {
    throw UsageError("--driver needs preview or lq_preview, got '" + driver + "'");
  }
  options.lane_change.UseDriver(driver_kind);
  if (args.Has("jobs")) {
    const std::string jobs = args.Get("jobs", "");
    size_t used = 0;
    int value = 0;
    try {
      value = std::stoi(jobs, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != jobs.size() || value < 1 || value > 256) {
      throw UsageError("--jobs needs a whole number in [1, 256], got '" + jobs + "'");
    }
    options.jobs = value;
  }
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
  char line[256];
  std::snprintf(line, sizeof line, "report: %s/report.md (%zu files); wall time %.1f s\n",
                options.out_dir.c_str(), result.files.size(), wall_s);
  std::cout << line;
  return result.any_diverged ? 1 : 0;
}

}  // namespace yawlab::cli
