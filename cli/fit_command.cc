// yawlab fit: fit vehicle/tire parameters and the road friction to measured traces (Ceres), or,
// with no --free, validate the model against them (tuning/fit.h has the method).
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/interrupt.h"
#include "model/io/atomic_file.h"
#include "model/io/vehicle_io.h"
#include "tuning/fit.h"
#include "tuning/fit_data_checks.h"
#include "validation/plot.h"

namespace yawlab::cli {

namespace {
// "a=b,c=d" -> {a: b, c: d}.
std::map<std::string, std::string> ParsePairs(const std::string& option, const std::string& text) {
  std::map<std::string, std::string> out;
  for (const std::string& item : SplitList(text)) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == item.size()) {
      throw UsageError("--" + option + ": expected NAME=VALUE, got '" + item + "'");
    }
    const std::string key = item.substr(0, eq);
    if (!out.emplace(key, item.substr(eq + 1)).second) {
      throw UsageError("--" + option + ": '" + key + "' is given twice");
    }
  }
  return out;
}

std::string Stem(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const size_t dot = name.rfind('.');
  return dot == std::string::npos || dot == 0 ? name : name.substr(0, dot);
}

// Writes the report folder; returns the PNG names written (plots are optional extras: a missing
// gnuplot is a warning).
void WriteReport(const std::string& dir, const FitResult& result) {
  EnsureDirectory(dir);
  std::vector<std::string> pngs;
  std::set<std::string> stems;
  for (size_t t = 0; t < result.curves.size(); ++t) {
    std::string stem = Stem(result.curves[t].file);
    if (!stems.insert(stem).second) stem += "_" + std::to_string(t);
    const std::string csv_name = "fit_curves_" + stem + ".csv";
    const std::string csv = dir + "/" + csv_name;
    WriteFileAtomic(csv, FitCurvesCsv(result.curves[t]));
    for (int c = 0; c < kNumFitChannels; ++c) {
      if (result.curves[t].measured[c].empty()) continue;
      const std::string column = FitChannelColumn(static_cast<FitChannel>(c));
      PlotSpec spec;
      spec.title =
          stem + ": " + column + (result.solved ? ", measured vs fitted" : ", measured vs model");
      spec.x_label = "t (s)";
      spec.y_label = column + " (" + FitChannelUnit(static_cast<FitChannel>(c)) + ")";
      spec.series.push_back(
          {csv, "t_s", "measured_" + column, "measured", 1.0, "lines lw 1 lc rgb '#999999'"});
      if (result.solved) {
        spec.series.push_back({csv, "t_s", "before_" + column, "start parameters", 1.0,
                               "lines dt 2 lw 1.5 lc rgb '#1f77b4'"});
      }
      spec.series.push_back({csv, "t_s", "fitted_" + column, result.solved ? "fitted" : "model",
                             1.0, "lines lw 2 lc rgb '#d62728'"});
      const std::string png = stem + "_" + column + ".png";
      std::string error;
      if (RenderPlot(spec, dir + "/" + png, &error)) {
        pngs.push_back(png);
      } else {
        std::cerr << "yawlab fit: warning: " << error << "\n";
      }
    }
  }
  WriteFileAtomic(dir + "/report.md", FitReportMarkdown(result, pngs));
  WriteFileAtomic(dir + "/fit.json", FitResultJson(result).dump(2) + "\n");
}

}  // namespace

const VerbSpec kFitSpec = {
    "fit",
    {"[--trace FILE.csv,...] [--vehicle FILE] [--free NAME,...] [--out FILE] [--report DIR] "
     "[--map LOG=OURS,...] [--loss huber|none] [--segments N] [--noise CHANNEL=SIGMA,...] "
     "[--mu MU] [--speed-mode auto|prescribed|torques] [--min-r2 R2] [--max-step-s H] "
     "[--no-data-checks] [--no-brakes] [--verbose]"},
    "Fits the named vehicle parameters (and friction_coefficient, the road's) to measured "
    "traces by running the 8-DOF model on them (Ceres, automatic derivatives, multiple "
    "shooting), or with no --free reports how well the model reproduces them.",
    {{"trace", "FILE.csv,...",
      "CSV traces (default: DATA/traces/chirp_20mps_limit.csv); columns t_s, a steering column "
      "(delta_rw_rad or steer_sw_deg), vx_mps or brake_*_Nm, and measured channels: "
      "yaw_rate_radps, ay_mps2, beta_rad, roll_rad, omega_*_radps (vx_mps, ax_mps2 with brake "
      "torques); optional mu"},
     {"vehicle", "FILE", "start vehicle (default: DATA/vehicles/paper_sedan.json)"},
     {"free", "NAME,...",
      "parameters to fit: any vehicle field by its key name (e.g. "
      "cornering_stiffness_N_per_rad, yaw_inertia_kgm2) and friction_coefficient"},
     {"out", "FILE", "write the fitted vehicle file (atomically)"},
     {"report", "DIR", "write report.md, fit.json, the curves CSV and a PNG per channel"},
     {"map", "LOG=OURS,...",
      "rename a log's columns to ours (e.g. YawRate=yaw_rate_radps,time=t_s); LOG[UNIT] "
      "converts from the log's unit (Speed[km/h]=vx_mps, YawRate[deg/s]=yaw_rate_radps, "
      "LatAcc[g]=ay_mps2, Steer[deg]=delta_rw_rad) and -LOG flips the sign "
      "(-YawRate=yaw_rate_radps)"},
     {"loss", "huber|none", "huber (robust to outliers, threshold 1.345 sigma) or none (default)"},
     {"segments", "N",
      "multiple-shooting segments per trace (default: one per started 8 s; 1 = single "
      "shooting)"},
     {"noise", "CHANNEL=SIGMA,...", "channel noise sigmas (default: estimated from each trace)"},
     {"mu", "MU",
      "friction where a trace has no mu column; the start value when friction_coefficient is "
      "free (default 1)"},
     {"speed-mode", "auto|prescribed|torques",
      "auto (default: brake torques as inputs if the trace has all four brake_*_Nm columns, "
      "else the measured speed prescribed), prescribed, torques"},
     {"max-step-s", "H",
      "RK4 sub-step bound (default 0.001 s); a coarser step is faster, and in prescribed-speed "
      "mode the wheel spin is slowed to stay stable at it"},
     {"min-r2", "R2", "quality gate: every fitted channel's R^2 at least this (default 0.8)"},
     {"no-data-checks", "", "skip the unit and sign checks of the traces' kinematics"},
     {"no-brakes", "",
      "prescribed speed: where the speed falls the wheels roll along instead of braking (the "
      "deceleration is the speed's alone; for a log whose speed's slope is not the car's "
      "braking, docs/fit.md); default: all four brake"},
     {"verbose", "", "Ceres' iteration log (progress goes to stderr for any solve > 1 s)"}},
    "Ctrl-C ends the solve at the next iteration and writes the best iterate (marked "
    "interrupted). Before fitting, each trace's kinematics are checked (ay against vx*r + "
    "dvy/dt, the yaw rate against the steering): a unit or sign mistake exits 2 naming it and "
    "its factor.\n"
    "Exit code: 0 done (warnings such as a poorly determined parameter go to stderr); 1 the "
    "quality gate failed (a channel's R^2 < --min-r2, a parameter at a bound, an unidentifiable "
    "direction), the solver failed, the fitted model diverged or fails the vehicle checks (then "
    "--out is not written; the report is), or the fit was interrupted; 2 bad usage or input.",
    {}};

int Fit(const std::vector<std::string>& argv) {
  const Args args(argv, kFitSpec);
  if (args.help()) {
    std::cout << kFitSpec.Help();
    return 0;
  }
  FitOptions options;
  options.free = SplitList(args.Get("free", ""));
  CheckFreeNames(options.free);  // before any file is read: a typo is the likeliest mistake
  const std::string loss = args.Get("loss", "none");
  if (loss == "huber") {
    options.loss = FitLoss::kHuber;
  } else if (loss != "none") {
    throw UsageError("--loss: expected huber or none, got '" + loss + "'");
  }
  if (args.Has("segments")) {
    const double n = ParseNumber("segments", args.Get("segments", ""));
    if (n < 1 || n > 1000 || n != std::floor(n)) {
      throw UsageError("--segments: expected an integer in [1, 1000], got '" +
                       args.Get("segments", "") + "'");
    }
    options.segments = static_cast<int>(n);
  }
  for (const auto& [channel, sigma] : ParsePairs("noise", args.Get("noise", ""))) {
    options.noise[channel] = ParseNumber("noise", sigma);
  }
  if (args.Has("mu")) options.friction_coefficient = ParseNumber("mu", args.Get("mu", ""));
  const std::string mode = args.Get("speed-mode", "auto");
  if (mode == "prescribed") {
    options.speed_mode = SpeedMode::kPrescribed;
  } else if (mode == "torques") {
    options.speed_mode = SpeedMode::kTorques;
  } else if (mode != "auto") {
    throw UsageError("--speed-mode: expected auto, prescribed or torques, got '" + mode + "'");
  }
  options.verbose = args.Flag("verbose");
  options.prescribed_brakes = !args.Flag("no-brakes");
  if (args.Has("max-step-s")) {
    options.max_step_s = ParseNumber("max-step-s", args.Get("max-step-s", ""));
    if (!(options.max_step_s >= 1e-4 && options.max_step_s <= 0.05)) {
      throw UsageError("--max-step-s: expected a step in [0.0001, 0.05] s, got '" +
                       args.Get("max-step-s", "") + "'");
    }
  }
  if (args.Has("min-r2")) {
    options.min_r2 = ParseNumber("min-r2", args.Get("min-r2", ""));
    if (!(options.min_r2 <= 1.0)) {
      throw UsageError("--min-r2: expected a number <= 1 (R^2 of a perfect fit), got '" +
                       args.Get("min-r2", "") + "'");
    }
  }
  const std::map<std::string, std::string> column_map = ParsePairs("map", args.Get("map", ""));

  const std::vector<std::string> files =
      SplitList(args.Get("trace", DataDir() + "/traces/chirp_20mps_limit.csv"));
  if (files.empty()) throw UsageError("--trace: no file given");
  std::vector<FitTrace> traces;
  for (const std::string& f : files) traces.push_back(LoadFitTrace(f, column_map));
  const std::string vehicle_file = args.Get("vehicle", DataDir() + "/vehicles/paper_sedan.json");
  const NamedVehicle start = LoadNamedVehicle(vehicle_file);
  // Units and signs first: a log in km/h or ISO 8855 signs fits confidently and wrongly.
  if (!args.Flag("no-data-checks")) {
    for (const FitTrace& t : traces) RequireConsistentTrace(t, start.params);
  }

  // The destinations are checked (and their folders made) before the fit, not after it.
  if (args.Has("out") && !options.free.empty()) PrepareOutputFile(args.Get("out", ""));
  if (args.Has("report")) PrepareOutputFile(args.Get("report", "") + "/report.md");

  // Ctrl-C ends the solve at the next iteration; the best iterate is written like a finished fit
  // (marked interrupted, exit code 1), so an hour of fitting is never lost.
  options.stop_requested = [](int) { return InterruptScope::requested(); };
  const FitResult result = [&] {
    const InterruptScope interrupt;
    return FitVehicle(traces, start.params, options);
  }();
  std::cout << FitSummaryText(result) << std::flush;
  for (const std::string& w : result.warnings) std::cerr << "yawlab fit: warning: " << w << "\n";
  // Timings go to stderr only: stdout and the files are the same bytes on every run.
  std::cerr << "yawlab fit: Ceres solve " << result.solve_time_s << " s, whole fit "
            << result.total_time_s << " s\n";

  // Why the fitted vehicle may not be written ("" when it may); the report is written regardless.
  std::string refused;
  if (result.solved && !result.ok) {
    refused = "the fit failed (" + result.termination + ")";
  } else if (result.solved && !result.gate_passed) {
    refused = "the fit fails the quality gate (" + std::to_string(result.gate_failures.size()) +
              " reason(s), above)";
  } else if (result.solved) {
    try {
      CheckVehicle(result.vehicle, args.Get("out", "fitted vehicle"), "params",
                   "the fitted vehicle's");
    } catch (const InputError& e) {
      refused = std::string("the fitted vehicle fails the physics checks: ") + e.what();
    }
  }
  if (args.Has("out")) {
    const std::string out = args.Get("out", "");
    if (!result.solved) {
      std::cerr << "yawlab fit: warning: no free parameters, --out not written\n";
    } else if (!refused.empty()) {
      std::cerr << "yawlab fit: " << refused << "; " << out << " not written\n";
    } else {
      std::string description = "'" + start.name + "' fitted by yawlab fit to";
      for (const std::string& f : files) description += " " + f;
      description += "; free:";
      for (const std::string& n : options.free) description += " " + n;
      if (result.interrupted) description += "; INTERRUPTED: the best iterate, not converged";
      if (result.friction_free) {
        description += "; the road's friction_coefficient (not a vehicle field) = " +
                       std::to_string(result.friction_coefficient);
      }
      WriteFileAtomic(out, VehicleToJson(result.vehicle, start.name + "_fit", description));
      std::cout << "wrote " << out << "\n";
    }
  }
  if (args.Has("report")) {
    const std::string dir = args.Get("report", "");
    WriteReport(dir, result);
    std::cout << "wrote " << dir << "/report.md, " << dir << "/fit.json\n";
  }
  return result.ok && !result.interrupted && refused.empty() ? 0 : 1;
}

}  // namespace yawlab::cli
