// `yawlab suite`: one controller against the uncontrolled car on the paper's three scenarios
// (validation/comparison.h) and the standard tests (FMVSS 126 sine with dwell, ISO 3888-1/-2 at
// two frictions, ISO 7401 step steer, ISO 4138 understeer gradient), written as one Markdown
// report with its tables, CSV files and PNG plots.
//
// The runs are independent simulations; they are spread over `jobs` threads (std::thread), each
// writing into its own slot, and every file is written afterwards in a fixed order, so the output
// is byte-for-byte the same whatever the number of threads. The report holds no timing and no
// thread count; the wall time is printed by the command only.
//
// Layout under the output folder:
//   report.md                         the report (links every plot, holds every table)
//   suite_summary.json                the verdicts, machine-readable (SuiteSummaryJson below)
//   paper/                            RunComparison's output for the paper's scenarios
//   fmvss126/fmvss126_runs.csv        every sine-with-dwell run with its figures and verdict
//   fmvss126/fmvss126_sis.csv         the slowly increasing steer fits (A)
//   fmvss126/*.png, plotdata/, traces/
//   iso3888/iso3888_searches.csv      highest entry speed passed per test, friction, controller
//   iso3888/iso3888_runs.csv          every run of the speed searches
//   iso3888/*.png, cones_*.csv, paths/
//   iso7401/iso7401_step.csv, iso4138.csv, *.png, traces/
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "tuning/parallel_map.h"  // ParallelFor
#include "validation/comparison.h"
#include "validation/fmvss126.h"
#include "validation/iso3888.h"
#include "validation/iso7401.h"

namespace yawlab {

struct SuiteOptions {
  std::string controller = "";  // a controller file, or "none"
  std::string out_dir = "results/suite";
  std::string data_dir;                      // the shipped data folder (scenarios, controllers)
  std::string base_scenario;                 // "" = DATA/scenarios/standard/base_80kmh_mu1.json
  std::vector<std::string> paper_scenarios;  // empty = the paper's three shipped scenarios
  std::string vehicle_file;  // "" = each scenario's own; else the nominal vehicle of all of them
  int jobs = 0;              // 0 = std::thread::hardware_concurrency()
  bool plots = true;
  std::string command_line;  // how to reproduce this report (printed in it)
  // The standard tests' settings (defaults: the values each header documents).
  Fmvss126Config fmvss126;
  Iso7401Config iso7401;
  Iso4138Config iso4138;
  LaneChangeConfig lane_change;
  std::vector<double> lane_change_mu = {1.0, 0.6};
};

struct SuiteControllerResult {
  std::string label;
  ControllerSpec spec;
  Fmvss126Result fmvss126;
  Iso4138Result iso4138[2];  // [0] left, [1] right
  Iso7401Result iso7401;
  // [part index * lane_change_mu.size() + mu index]; part index 0 = ISO 3888-1, 1 = ISO 3888-2.
  std::vector<SpeedSearch> lane_change;
};

struct SuiteResult {
  ComparisonResult paper;
  std::vector<SuiteControllerResult> controllers;  // "none" first
  std::vector<std::string> files;                  // everything written, report.md last
  std::vector<std::string> warnings;               // plots that could not be drawn
  bool any_diverged = false;
};

// Runs everything and writes the report. Throws on bad input (InputError) or unwritable output.
SuiteResult RunSuite(const SuiteOptions& options);

// What `yawlab suite` prints: one line per test and controller.
std::string SuiteSummary(const SuiteResult& result, const SuiteOptions& options);

// suite_summary.json: the verdicts of every controller, machine-readable. Keys in this order;
// numbers in SI-or-named units as the key says; null where a figure does not exist (NaN).
//   format: "yawlab suite summary 1"
//   controllers: [ one object per controller, "none" first:
//     controller: its label (as in every table and CSV)
//     fmvss126: { a_deg, runs (count), passed (count), compliant (bool, Fmvss126Result::
//                 compliant), first_failure: null when compliant, else { direction ("left",
//                 "right"; null when A was not determined), multiple (of A), amplitude_deg,
//                 reason (SwdFailureReason, "run missing", or why A is unknown) } }
//     iso3888_1, iso3888_2: [ per friction of lane_change_mu, in its order: { mu,
//                 highest_passed_kmh (null: even min_speed_kmh ... nothing passed),
//                 passed_at_max (bool) } ]
//     iso7401: { amplitude_sw_deg, yaw_rate_gain_per_s (steady-state yaw rate / steering-wheel
//                 angle), yaw_rate_response_time_s, yaw_rate_overshoot_pct }
//     iso4138: { understeer_gradient_left_deg_per_g, understeer_gradient_right_deg_per_g }
//     paper: [ per paper scenario, in order: { scenario, status, peak_abs_beta_rad,
//                 yaw_rate_rms_error_radps, spun (the 15 deg verdict) } ] ]
// It holds no paths, times or thread counts: the same bytes for any --jobs.
std::string SuiteSummaryJson(const SuiteResult& result, const SuiteOptions& options);

}  // namespace yawlab
