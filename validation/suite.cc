#include "validation/suite.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "model/io/scenario_io.h"
#include "model/io/vehicle_io.h"
#include "model/units.h"
#include "validation/plot.h"
#include "validation/report.h"
#include "validation/result_codec.h"

namespace yawlab {
namespace {

const char* PartTag(Iso3888Part part) {
  return part == Iso3888Part::kDoubleLaneChange ? "iso3888_1" : "iso3888_2";
}

const char* PartShort(Iso3888Part part) {
  return part == Iso3888Part::kDoubleLaneChange ? "ISO 3888-1" : "ISO 3888-2";
}

std::string MuTag(double mu) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "mu%.2f", mu);
  std::string s = buf;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s;
}

std::string FirstFailureText(const Fmvss126Failure& f) {
  if (!f.any) return "-";
  if (f.direction == 0) return f.reason;
  return FixedOrDash(f.multiple, 2) + "A " + (f.direction < 0 ? "left" : "right") + " (" +
         FixedOrDash(f.amplitude_deg, 1) + " deg): " + f.reason;
}

std::string Cones(int n) { return std::to_string(n) + (n == 1 ? " cone" : " cones"); }

std::string SpeedText(const SpeedSearch& s, const LaneChangeConfig& c) {
  if (s.passed_at_max) return ">= " + FixedOrDash(c.max_speed_kmh, 0);
  if (!std::isfinite(s.highest_passed_kmh)) return "< " + FixedOrDash(c.min_speed_kmh, 0);
  return FixedOrDash(s.highest_passed_kmh, 0);
}

// One plot to draw in the last stage.
struct PlotJob {
  PlotSpec spec;
  std::string path;
};

PlotJob MakePlotJob(std::string path, std::string title, std::string x_label, std::string y_label) {
  PlotJob job;
  job.path = std::move(path);
  job.spec.title = std::move(title);
  job.spec.x_label = std::move(x_label);
  job.spec.y_label = std::move(y_label);
  return job;
}

std::string Relative(const std::string& path, const std::string& out_dir) {
  return path.compare(0, out_dir.size() + 1, out_dir + "/") == 0 ? path.substr(out_dir.size() + 1)
                                                                 : path;
}

// A figure as the CSV tables print it (9 significant digits, so 19.9 and not
// 19.900000000000002), null when it does not exist.
nlohmann::ordered_json NumberOrNull(double v) {
  if (!std::isfinite(v)) return nullptr;
  return std::stod(FormatCsvNumber(v));
}

}  // namespace

std::string SuiteSummaryJson(const SuiteResult& result, const SuiteOptions& options) {
  using Json = nlohmann::ordered_json;
  const size_t n_mu = options.lane_change_mu.size();
  Json controllers = Json::array();
  for (const SuiteControllerResult& c : result.controllers) {
    Json j;
    j["controller"] = c.label;
    const Fmvss126Result& f = c.fmvss126;
    Json fmvss;
    fmvss["a_deg"] = NumberOrNull(f.a_deg);
    fmvss["runs"] = static_cast<int>(f.runs.size());
    fmvss["passed"] = f.passed();
    const Fmvss126Failure failure = f.first_failure();
    fmvss["compliant"] = !failure.any;
    if (failure.any) {
      Json first;
      first["direction"] =
          failure.direction == 0 ? Json(nullptr) : Json(failure.direction < 0 ? "left" : "right");
      first["multiple"] = NumberOrNull(failure.multiple);
      first["amplitude_deg"] = NumberOrNull(failure.amplitude_deg);
      first["reason"] = failure.reason;
      fmvss["first_failure"] = first;
    } else {
      fmvss["first_failure"] = nullptr;
    }
    j["fmvss126"] = fmvss;
    for (size_t part = 0; part < 2; ++part) {
      Json list = Json::array();
      for (size_t mi = 0; mi < n_mu; ++mi) {
        const SpeedSearch& s = c.lane_change[part * n_mu + mi];
        Json e;
        e["mu"] = NumberOrNull(s.mu);
        e["highest_passed_kmh"] = NumberOrNull(s.highest_passed_kmh);
        e["passed_at_max"] = s.passed_at_max;
        list.push_back(e);
      }
      j[part == 0 ? "iso3888_1" : "iso3888_2"] = list;
    }
    const Iso7401Result& step = c.iso7401;
    Json iso7401;
    iso7401["amplitude_sw_deg"] = NumberOrNull(step.amplitude_deg);
    iso7401["yaw_rate_gain_per_s"] = NumberOrNull(step.yaw_rate.gain);
    iso7401["yaw_rate_response_time_s"] = NumberOrNull(step.yaw_rate.response_time_s);
    iso7401["yaw_rate_overshoot_pct"] = NumberOrNull(100.0 * step.yaw_rate.overshoot);
    j["iso7401"] = iso7401;
    Json iso4138;
    iso4138["understeer_gradient_left_deg_per_g"] =
        NumberOrNull(c.iso4138[0].understeer_gradient_deg_per_g);
    iso4138["understeer_gradient_right_deg_per_g"] =
        NumberOrNull(c.iso4138[1].understeer_gradient_deg_per_g);
    j["iso4138"] = iso4138;
    Json paper = Json::array();
    for (const ComparisonRun& r : result.paper.runs) {
      if (r.controller != c.label) continue;
      Json e;
      e["scenario"] = r.scenario;
      e["status"] = RunStatusName(r.status);
      e["peak_abs_beta_rad"] = NumberOrNull(r.metrics.peak_abs_beta_rad);
      e["yaw_rate_rms_error_radps"] = NumberOrNull(r.metrics.yaw_rate_rms_error_radps);
      e["spun"] = r.metrics.spun;
      paper.push_back(e);
    }
    j["paper"] = paper;
    controllers.push_back(j);
  }
  Json root;
  root["format"] = "yawlab suite summary 1";
  root["controllers"] = controllers;
  return root.dump(2) + "\n";
}

SuiteResult RunSuite(const SuiteOptions& options) {
  const std::string& out = options.out_dir;
  const std::string data = options.data_dir;
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  // ---- Inputs ----
  const std::string base_file = options.base_scenario.empty()
                                    ? data + "/scenarios/standard/base_80kmh_mu1.json"
                                    : options.base_scenario;
  Scenario base = LoadScenario(base_file);
  std::vector<std::string> paper_files = options.paper_scenarios;
  if (paper_files.empty()) {
    for (const char* name : {"dlc_gravel", "jturn_slippery", "jturn_ice_entry"}) {
      paper_files.push_back(data + "/scenarios/" + name + ".json");
    }
  }
  std::vector<Scenario> paper;
  for (const std::string& f : paper_files) paper.push_back(LoadScenario(f));
  if (!options.vehicle_file.empty()) {
    const VehicleParamsd vehicle = LoadVehicle(options.vehicle_file);
    base = WithVehicle(base, vehicle, options.vehicle_file);
    for (Scenario& s : paper) s = WithVehicle(s, vehicle, options.vehicle_file);
  }
  std::vector<ControllerSpec> specs = {LoadControllerSpec("none")};
  const ControllerSpec tested = LoadControllerSpec(options.controller);
  if (tested.type != "none") specs.push_back(tested);

  SuiteResult result;
  std::set<std::string> used;
  for (const ControllerSpec& spec : specs) {
    SuiteControllerResult c;
    c.spec = spec;
    c.label = spec.name;
    for (int k = 2; used.count(c.label); ++k) c.label = spec.name + "_" + std::to_string(k);
    used.insert(c.label);
    c.fmvss126.controller = c.label;
    c.fmvss126.config = options.fmvss126;
    c.lane_change.resize(2 * options.lane_change_mu.size());
    result.controllers.push_back(std::move(c));
  }
  const size_t n_ctrl = result.controllers.size();
  const size_t n_mu = options.lane_change_mu.size();
  EnsureDirectory(out);

  // ---- Stage 1: the paper's scenarios, each controller's SIS -> ISO 4138 -> ISO 7401 chain and
  // the lane-change speed searches; over threads and MPI ranks (each job says what it sets). The
  // comparison writes its files itself: it stays job 0, which runs on the root rank. ----
  std::vector<ParallelJob> stage1;
  stage1.push_back(MakeJob(
      [&]() {
        result.paper =
            RunComparison(paper, specs, out + "/paper", options.plots, options.command_line);
      },
      [&](auto& io) { io(result.paper); }));
  for (size_t ci = 0; ci < n_ctrl; ++ci) {
    SuiteControllerResult& slot = result.controllers[ci];  // what its jobs set
    stage1.push_back(MakeJob(
        [&, ci]() {
          SuiteControllerResult& c = result.controllers[ci];
          c.fmvss126.sis[0] = RunSlowlyIncreasingSteer(base, c.spec, -1, options.fmvss126);
          c.fmvss126.sis[1] = RunSlowlyIncreasingSteer(base, c.spec, 1, options.fmvss126);
          c.fmvss126.a_deg = CombineA(c.fmvss126.sis[0], c.fmvss126.sis[1], &c.fmvss126.error);
          Iso4138Config ramp = options.iso4138;
          if (std::isfinite(c.fmvss126.a_deg)) {
            ramp.max_steer_deg = std::min(ramp.max_steer_deg, 2.0 * c.fmvss126.a_deg);
          }
          c.iso4138[0] =
              RunSteadyStateRamp(base, c.spec, -1, ramp, options.iso7401.target_ay_mps2, false);
          c.iso4138[1] =
              RunSteadyStateRamp(base, c.spec, 1, ramp, options.iso7401.target_ay_mps2, true);
          const double amplitude =
              c.iso4138[options.iso7401.direction < 0 ? 0 : 1].steer_at_target_ay_deg;
          if (std::isfinite(amplitude)) {
            c.iso7401 = RunStepSteerAtTargetAy(base, c.spec, amplitude, options.iso7401, true);
          } else {
            c.iso7401.status = RunStatus::kCompleted;
            c.iso7401.message = "the ISO 4138 ramp never reached the target ay";
            c.iso7401.yaw_rate.error = c.iso7401.ay.error = c.iso7401.message;
          }
        },
        [&slot](auto& io) {
          io(slot.fmvss126.sis[0]);
          io(slot.fmvss126.sis[1]);
          io(slot.fmvss126.a_deg);
          io(slot.fmvss126.error);
          io(slot.iso4138[0]);
          io(slot.iso4138[1]);
          io(slot.iso7401);
        }));
    for (size_t part = 0; part < 2; ++part) {
      for (size_t mi = 0; mi < n_mu; ++mi) {
        SpeedSearch& search = slot.lane_change[part * n_mu + mi];
        stage1.push_back(MakeJob(
            [&, ci, part, mi]() {
              SuiteControllerResult& c = result.controllers[ci];
              Scenario b = base;
              b.friction = FrictionMap();
              b.friction.mu = options.lane_change_mu[mi];
              c.lane_change[part * n_mu + mi] = SearchHighestPassedSpeed(
                  b, c.spec,
                  part == 0 ? Iso3888Part::kDoubleLaneChange : Iso3888Part::kObstacleAvoidance,
                  options.lane_change);
            },
            [&search](auto& io) { io(search); }));
      }
    }
  }
  RunJobs(jobs, stage1);

  // ---- Stage 2: the sine-with-dwell series. ----
  struct SwdJob {
    size_t controller;
    SwdAmplitude amplitude;
    int direction;
    bool keep_trace;
  };
  std::vector<SwdJob> swd;
  for (size_t ci = 0; ci < n_ctrl; ++ci) {
    const std::vector<SwdAmplitude> amps =
        SwdAmplitudes(result.controllers[ci].fmvss126.a_deg, options.fmvss126);
    // Traces kept for the figures: the left runs at the amplitude nearest 5A and at the final one.
    size_t near5 = 0;
    for (size_t k = 0; k < amps.size(); ++k) {
      if (std::abs(amps[k].multiple - 5.0) < std::abs(amps[near5].multiple - 5.0)) near5 = k;
    }
    for (size_t k = 0; k < amps.size(); ++k) {
      for (int direction : {-1, 1}) {
        swd.push_back(
            {ci, amps[k], direction, direction < 0 && (k == near5 || k + 1 == amps.size())});
      }
    }
  }
  std::vector<SwdRun> swd_runs(swd.size());
  ParallelMap(jobs, &swd_runs, [&](size_t i) {
    const SwdJob& j = swd[i];
    return RunSineWithDwell(base, result.controllers[j.controller].spec, j.amplitude.multiple,
                            j.amplitude.amplitude_deg, j.direction, options.fmvss126, j.keep_trace);
  });
  for (size_t i = 0; i < swd.size(); ++i) {
    result.controllers[swd[i].controller].fmvss126.runs.push_back(std::move(swd_runs[i]));
  }

  // ---- Stage 3: files, plots, report (the root rank only). ----
  for (const ComparisonRun& r : result.paper.runs) {
    if (r.status == RunStatus::kDiverged) result.any_diverged = true;
  }
  if (!Ranks::root()) return result;
  std::vector<PlotJob> plots;
  const auto write = [&](const std::string& path, const std::string& content) {
    WriteFileAtomic(path, content);
    result.files.push_back(path);
  };

  // FMVSS 126 files.
  const std::string fdir = out + "/fmvss126";
  EnsureDirectory(fdir + "/plotdata");
  EnsureDirectory(fdir + "/traces");
  std::vector<Fmvss126Result> fmvss;
  for (const SuiteControllerResult& c : result.controllers) fmvss.push_back(c.fmvss126);
  write(fdir + "/fmvss126_runs.csv", Fmvss126RunsCsv(fmvss));
  {
    std::string sis =
        "controller,direction,status,a_deg,slope_mps2_per_deg,intercept_mps2,r_squared,samples,"
        "window_from_s,window_to_s,min_speed_kmh,max_speed_kmh,error\n";
    for (const Fmvss126Result& f : fmvss) {
      for (const SisRun& r : f.sis) {
        const SisFigures& s = r.figures;
        sis += f.controller + "," + (s.direction < 0 ? "left" : "right") + "," +
               RunStatusName(r.status) + "," + FormatCsvNumber(s.a_deg) + "," +
               FormatCsvNumber(s.fit.slope) + "," + FormatCsvNumber(s.fit.intercept) + "," +
               FormatCsvNumber(s.fit.r_squared) + "," + std::to_string(s.fit.n) + "," +
               FormatCsvNumber(s.window_from_s) + "," + FormatCsvNumber(s.window_to_s) + "," +
               FormatCsvNumber(s.min_speed_kmh) + "," + FormatCsvNumber(s.max_speed_kmh) + "," +
               CsvText(s.error) + "\n";
      }
    }
    write(fdir + "/fmvss126_sis.csv", sis);
  }
  PlotJob ratio_plot =
      MakePlotJob(fdir + "/fmvss126_yaw_rate_ratios.png",
                  "FMVSS 126: yaw rate after COS as a share of the first peak after reversal",
                  "steering-wheel amplitude (deg)", "yaw-rate ratio (%)");
  ratio_plot.spec.extra_commands = {
      "set yrange [-20:120]",
      "set arrow from graph 0, first 35 to graph 1, first 35 nohead dt 2 lc rgb 'black'",
      "set arrow from graph 0, first 20 to graph 1, first 20 nohead dt 3 lc rgb 'black'",
      "set label 'limit COS+1.000 s (35 %)' at graph 0.01, first 38",
      "set label 'limit COS+1.750 s (20 %)' at graph 0.01, first 16"};
  PlotJob disp_plot =
      MakePlotJob(fdir + "/fmvss126_lateral_displacement.png",
                  "FMVSS 126: lateral displacement at BOS + 1.07 s (double integral of ay)",
                  "amplitude (multiples of A)", "lateral displacement (m)");
  disp_plot.spec.extra_commands = {
      "set arrow from graph 0, first 1.83 to graph 1, first 1.83 nohead dt 2 lc rgb 'black'",
      "set arrow from first 5, graph 0 to first 5, graph 1 nohead dt 3 lc rgb 'black'",
      "set label '1.83 m from 5A' at first 5.1, first 1.9"};
  PlotJob swd_yaw_plot =
      MakePlotJob(fdir + "/fmvss126_yaw_rate_traces.png",
                  "FMVSS 126: yaw rate of left runs near 5A and at the final amplitude", "t (s)",
                  "yaw rate (deg/s)");
  PlotJob swd_steer_plot = MakePlotJob(fdir + "/fmvss126_steering_traces.png",
                                       "FMVSS 126: steering-wheel angle of the same runs", "t (s)",
                                       "steering-wheel angle (deg)");
  for (SuiteControllerResult& c : result.controllers) {
    for (int direction : {-1, 1}) {
      const std::string name = c.label + (direction < 0 ? "_left" : "_right");
      std::string csv =
          "amplitude_sw_deg,amplitude_multiple,ratio_1000_pct,ratio_1750_pct,"
          "lateral_displacement_m\n";
      for (const SwdRun& r : c.fmvss126.runs) {
        if (r.direction != direction) continue;
        csv += FormatCsvNumber(r.amplitude_deg) + "," + FormatCsvNumber(r.multiple) + "," +
               FormatCsvNumber(100.0 * r.figures.ratio_1000) + "," +
               FormatCsvNumber(100.0 * r.figures.ratio_1750) + "," +
               FormatCsvNumber(r.figures.lateral_displacement_m) + "\n";
      }
      const std::string path = fdir + "/plotdata/" + name + ".csv";
      write(path, csv);
      const std::string dir_text = direction < 0 ? " left" : " right";
      const std::string point = direction < 0 ? "linespoints pt 7" : "linespoints pt 6 dt 2";
      ratio_plot.spec.series.push_back({path, "amplitude_sw_deg", "ratio_1000_pct",
                                        c.label + dir_text + " COS+1.000", 1.0, point});
      ratio_plot.spec.series.push_back({path, "amplitude_sw_deg", "ratio_1750_pct",
                                        c.label + dir_text + " COS+1.750", 1.0, point});
      disp_plot.spec.series.push_back(
          {path, "amplitude_multiple", "lateral_displacement_m", c.label + dir_text, 1.0, point});
    }
    for (SwdRun& r : c.fmvss126.runs) {
      if (r.trace.empty()) continue;
      SimulationResult sim;
      sim.trace = std::move(r.trace);
      r.trace.clear();
      char name[96];
      std::snprintf(name, sizeof name, "%s_%s_%.1fdeg", c.label.c_str(),
                    r.direction < 0 ? "left" : "right", r.amplitude_deg);
      const std::string path = fdir + "/traces/" + name + ".csv";
      write(path, TraceCsv(sim));
      char label[96];
      std::snprintf(label, sizeof label, "%s %.2fA (%.0f deg)", c.label.c_str(), r.multiple,
                    r.amplitude_deg);
      swd_yaw_plot.spec.series.push_back({path, "t_s", "yaw_rate_radps", label, kRadToDeg});
      swd_steer_plot.spec.series.push_back({path, "t_s", "steer_sw_deg", label, 1.0});
    }
  }
  plots.push_back(ratio_plot);
  plots.push_back(disp_plot);
  plots.push_back(swd_yaw_plot);
  plots.push_back(swd_steer_plot);

  // ISO 3888 files.
  const std::string ldir = out + "/iso3888";
  EnsureDirectory(ldir + "/paths");
  const VehicleParamsd plant = base.Plant();
  const BodyGeometry body = DefaultBody(plant);
  std::vector<Track> tracks;
  for (Iso3888Part part : {Iso3888Part::kDoubleLaneChange, Iso3888Part::kObstacleAvoidance}) {
    tracks.push_back(MakeIso3888Track(part, body.width_m, options.lane_change.run_up_m,
                                      options.lane_change.convention));
    write(ldir + "/cones_" + PartTag(part) + ".csv", TrackConesCsv(tracks.back()));
  }
  {
    std::string searches = "test,mu,controller,highest_passed_kmh,passed_at_max,speeds_tried\n";
    std::string runs =
        "test,mu,controller,entry_speed_kmh,measured_entry_speed_kmh,exit_speed_kmh,status,"
        "cones_hit,max_excess_m,reached_end,passed,peak_abs_beta_deg,peak_abs_ay_mps2,"
        "max_abs_steer_sw_deg\n";
    for (size_t part = 0; part < 2; ++part) {
      for (size_t mi = 0; mi < n_mu; ++mi) {
        for (const SuiteControllerResult& c : result.controllers) {
          const SpeedSearch& s = c.lane_change[part * n_mu + mi];
          std::string tried;
          for (const LaneChangeRun& r : s.runs) {
            tried += (tried.empty() ? "" : " ") + FixedOrDash(r.entry_speed_kmh, 0) +
                     (r.passed ? "+" : "-");
            runs +=
                std::string(PartTag(s.part)) + "," + FormatCsvNumber(s.mu) + "," + c.label + "," +
                FormatCsvNumber(r.entry_speed_kmh) + "," +
                FormatCsvNumber(r.measured_entry_speed_kmh) + "," +
                FormatCsvNumber(r.exit_speed_kmh) + "," + RunStatusName(r.status) + "," +
                std::to_string(r.cones.cones_hit) + "," + FormatCsvNumber(r.cones.max_excess_m) +
                "," + (r.cones.reached_end ? "1" : "0") + "," + (r.passed ? "1" : "0") + "," +
                FormatCsvNumber(r.peak_abs_beta_deg) + "," + FormatCsvNumber(r.peak_abs_ay_mps2) +
                "," + FormatCsvNumber(r.max_abs_steer_sw_deg) + "\n";
          }
          searches += std::string(PartTag(s.part)) + "," + FormatCsvNumber(s.mu) + "," + c.label +
                      "," + FormatCsvNumber(s.highest_passed_kmh) + "," +
                      (s.passed_at_max ? "1" : "0") + "," + tried + "\n";
        }
      }
    }
    write(ldir + "/iso3888_searches.csv", searches);
    write(ldir + "/iso3888_runs.csv", runs);
  }
  for (size_t part = 0; part < 2; ++part) {
    for (size_t mi = 0; mi < n_mu; ++mi) {
      for (SuiteControllerResult& c : result.controllers) {
        SpeedSearch& s = c.lane_change[part * n_mu + mi];
        const std::string stem = std::string(PartTag(s.part)) + "_" + MuTag(s.mu) + "_" + c.label;
        PlotJob job =
            MakePlotJob(ldir + "/" + stem + ".png",
                        std::string(PartShort(s.part)) + ", mu = " + FixedOrDash(s.mu, 2) + ", " +
                            c.label + ": highest pass and first fail",
                        "x (m)", "lateral position (m, positive to the left)");
        const Track& track = tracks[part];
        job.spec.extra_commands = {"set xrange [" + FixedOrDash(track.start_x_m - 10.0, 0) + ":" +
                                       FixedOrDash(track.end_x_m() + 30.0, 0) + "]",
                                   "set yrange [-2.5:6.5]"};
        job.spec.series.push_back({ldir + "/cones_" + PartTag(s.part) + ".csv", "x_m", "y_m",
                                   "cones", -1.0, "points pt 7 ps 0.8 lc rgb 'orange'"});
        for (LaneChangeRun* r : {&s.best, &s.first_fail}) {
          if (r->trace.empty()) continue;
          const bool pass = r == &s.best;
          const std::string path =
              ldir + "/paths/" + stem + "_" + FixedOrDash(r->entry_speed_kmh, 0) + "kmh.csv";
          write(path, BodyPathCsv(r->trace, plant, body));
          r->trace.clear();
          const std::string color = pass ? "lc rgb '#1f77b4'" : "lc rgb '#d62728'";
          const std::string what = FixedOrDash(r->entry_speed_kmh, 0) + " km/h " +
                                   (pass ? "pass" : "fail (" + Cones(r->cones.cones_hit) + ")");
          job.spec.series.push_back(
              {path, "x_m", "y_m", "CG " + what, -1.0, "lines lw 2 " + color});
          for (const char* corner : {"fl", "fr", "rl", "rr"}) {
            job.spec.series.push_back({path, std::string(corner) + "_x_m",
                                       std::string(corner) + "_y_m",
                                       std::string(corner) == "fl" ? "body corners " + what : "",
                                       -1.0, "lines lw 1 dt 3 " + color});
          }
        }
        plots.push_back(job);
      }
    }
  }

  // ISO 7401 and ISO 4138 files.
  const std::string sdir = out + "/iso7401";
  EnsureDirectory(sdir + "/traces");
  {
    std::string step =
        "controller,amplitude_sw_deg,status,yaw_rate_ss_degps,yaw_rate_gain_per_s,"
        "yaw_rate_response_time_s,yaw_rate_peak_time_s,yaw_rate_overshoot_pct,yaw_rate_drift_pct,"
        "ay_ss_mps2,ay_gain_mps2_per_deg,ay_response_time_s,ay_peak_time_s,ay_overshoot_pct,"
        "ay_drift_pct,steady_speed_kmh,runs,note\n";
    std::string ramp =
        "controller,direction,status,understeer_gradient_deg_per_g,steer_gradient_deg_per_g,"
        "ackermann_gradient_deg_per_g,r_squared,samples,mean_speed_kmh,max_ay_mps2,"
        "steer_at_target_ay_deg,error\n";
    for (const SuiteControllerResult& c : result.controllers) {
      const Iso7401Result& s = c.iso7401;
      step += c.label + "," + FormatCsvNumber(s.amplitude_deg) + "," + RunStatusName(s.status) +
              "," + FormatCsvNumber(s.yaw_rate.steady_value) + "," +
              FormatCsvNumber(s.yaw_rate.gain) + "," + FormatCsvNumber(s.yaw_rate.response_time_s) +
              "," + FormatCsvNumber(s.yaw_rate.peak_time_s) + "," +
              FormatCsvNumber(100.0 * s.yaw_rate.overshoot) + "," +
              FormatCsvNumber(100.0 * s.yaw_rate.steady_drift) + "," +
              FormatCsvNumber(s.ay.steady_value) + "," + FormatCsvNumber(s.ay.gain) + "," +
              FormatCsvNumber(s.ay.response_time_s) + "," + FormatCsvNumber(s.ay.peak_time_s) +
              "," + FormatCsvNumber(100.0 * s.ay.overshoot) + "," +
              FormatCsvNumber(100.0 * s.ay.steady_drift) + "," +
              FormatCsvNumber(s.steady_speed_kmh) + "," + std::to_string(s.runs) + "," +
              CsvText(s.yaw_rate.error) + "\n";
      for (const Iso4138Result& r : c.iso4138) {
        ramp += c.label + "," + (r.direction < 0 ? "left" : "right") + "," +
                RunStatusName(r.status) + "," + FormatCsvNumber(r.understeer_gradient_deg_per_g) +
                "," + FormatCsvNumber(r.steer_gradient_deg_per_g) + "," +
                FormatCsvNumber(r.ackermann_gradient_deg_per_g) + "," +
                FormatCsvNumber(r.fit.r_squared) + "," + std::to_string(r.fit.n) + "," +
                FormatCsvNumber(r.mean_speed_mps * 3.6) + "," + FormatCsvNumber(r.max_ay_mps2) +
                "," + FormatCsvNumber(r.steer_at_target_ay_deg) + "," + CsvText(r.error) + "\n";
      }
    }
    write(sdir + "/iso7401_step.csv", step);
    write(sdir + "/iso4138.csv", ramp);
  }
  PlotJob step_yaw = MakePlotJob(sdir + "/iso7401_yaw_rate.png", "ISO 7401 step steer: yaw rate",
                                 "t (s)", "yaw rate (deg/s)");
  PlotJob step_ay = MakePlotJob(sdir + "/iso7401_lateral_acceleration.png",
                                "ISO 7401 step steer: lateral acceleration", "t (s)", "ay (m/s^2)");
  PlotJob ramp_plot = MakePlotJob(sdir + "/iso4138_steer_vs_ay.png",
                                  "ISO 4138 slow ramp at 80 km/h: steering-wheel angle against ay",
                                  "ay (m/s^2)", "steering-wheel angle (deg)");
  for (SuiteControllerResult& c : result.controllers) {
    if (!c.iso7401.trace.empty()) {
      SimulationResult sim;
      sim.trace = std::move(c.iso7401.trace);
      c.iso7401.trace.clear();
      const std::string path = sdir + "/traces/" + c.label + "_step.csv";
      write(path, TraceCsv(sim));
      step_yaw.spec.series.push_back({path, "t_s", "yaw_rate_radps", c.label, kRadToDeg});
      step_ay.spec.series.push_back({path, "t_s", "ay_mps2", c.label, 1.0});
    }
    Iso4138Result& r = c.iso4138[1];
    if (!r.trace.empty()) {
      SimulationResult sim;
      sim.trace = std::move(r.trace);
      r.trace.clear();
      const std::string path = sdir + "/traces/" + c.label + "_ramp_right.csv";
      write(path, TraceCsv(sim));
      ramp_plot.spec.series.push_back({path, "ay_mps2", "steer_sw_deg", c.label, 1.0});
    }
  }
  plots.push_back(step_yaw);
  plots.push_back(step_ay);
  plots.push_back(ramp_plot);

  if (options.plots) {
    std::vector<std::string> errors(plots.size());
    std::vector<bool> ok(plots.size(), false);
    ParallelFor(jobs, plots.size(),
                [&](size_t i) { ok[i] = RenderPlot(plots[i].spec, plots[i].path, &errors[i]); });
    for (size_t i = 0; i < plots.size(); ++i) {
      if (ok[i]) {
        result.files.push_back(plots[i].path);
      } else {
        result.warnings.push_back(errors[i]);
      }
    }
  }
  for (const std::string& w : result.paper.warnings) result.warnings.push_back(w);
  const auto plot_link = [&](const std::string& path) {
    if (!options.plots) return std::string();
    for (const PlotJob& p : plots) {
      if (p.path != path) continue;
      bool drawn = false;
      for (const std::string& f : result.files) drawn = drawn || f == path;
      if (!drawn) return std::string();
    }
    const std::string rel = Relative(path, out);
    return "![" + rel + "](" + rel + ")\n\n";
  };

  // ---- The report. ----
  std::string md =
      "# yawlab suite: " + result.controllers.back().label + " against the uncontrolled car\n\n";
  md +=
      "Reproduce (from the repository root; `make build` builds `build/cli/yawlab` in "
      "Release):\n\n    make build\n    " +
      options.command_line + "\n\n";
  md += "Inputs: controller `" + (tested.file.empty() ? tested.name : tested.file) +
        "`; standard tests on `" + base_file + "` (" + base.description + "); paper scenarios:";
  for (const std::string& f : paper_files) md += " `" + f + "`";
  md +=
      ".\n\nThe standard tests run on the base scenario's plant (its nominal vehicle with the "
      "plant factors";
  for (const auto& [field, factor] : base.plant_factors)
    md += " " + field + " x" + FixedOrDash(factor, 2);
  md += "), integration step " + FixedOrDash(base.dt_s * 1000.0, 2) + " ms, controller step " +
        FixedOrDash(base.controller_dt_s * 1000.0, 2) +
        " ms. Every figure below is what this build "
        "measured; the definitions and simplifications are those of validation/fmvss126.h, "
        "iso3888.h, iso7401.h and driver_model.h, summarised in each section.\n\n";
  md +=
      "Contents: 1. the paper's scenarios; 2. FMVSS 126 sine with dwell; 3. ISO 3888-1 and "
      "ISO 3888-2 lane changes; 4. ISO 7401 step steer and ISO 4138 understeer gradient.\n\n";

  // 1. Paper.
  md += "## 1. The paper's scenarios\n\nFull output: [paper/report.md](paper/report.md).\n\n";
  md += ComparisonMarkdown(result.paper) + "\n";
  for (const std::string& png : result.paper.plot_files) {
    const std::string rel = Relative(png, out);
    md += "![" + rel + "](" + rel + ")\n";
  }
  md += "\n";

  // 2. FMVSS 126.
  const Fmvss126Config& fc = options.fmvss126;
  md += "## 2. FMVSS 126 / UN GTR 8 sine with dwell\n\n";
  md += "Slowly increasing steer at " + FixedOrDash(fc.speed_kmh, 0) +
        " km/h held by the PI speed "
        "holder, " +
        FixedOrDash(fc.sis_rate_deg_per_s, 1) +
        " deg/s, one run per direction; A = the "
        "steering-wheel angle at |ay| = " +
        FixedOrDash(fc.target_g, 2) +
        " g of the least-squares line "
        "of ay against steering over " +
        FixedOrDash(fc.regression_low_g, 3) +
        " g <= |ay| <= " + FixedOrDash(fc.regression_high_g, 3) +
        " g (before |ay| first exceeds the upper end), each "
        "direction rounded to 0.1 deg, A their mean magnitude. Sine with dwell: " +
        FixedOrDash(fc.frequency_hz, 1) + " Hz, " + FixedOrDash(fc.dwell_s * 1000.0, 0) +
        " ms dwell, coasting "
        "from " +
        FixedOrDash(fc.speed_kmh, 0) + " km/h on mu = " + FixedOrDash(base.friction.mu, 2) +
        ", amplitudes 1.5A, 2A, ... up to max(6.5A, 270 deg) (300 deg cap), left "
        "(counter-clockwise) first, then right. Processing (S7.11): 200 Hz trace; 12-pole "
        "phaseless Butterworth at 10 Hz (steering) and 6 Hz (yaw rate, ay); zeroing over the 1 s "
        "before the steering rate (0.1 s running average) exceeds 75 deg/s for 200 ms; BOS at "
        "5 deg; COS when the steering returns to zero after the dwell; the yaw-rate peak is the "
        "first local peak after the steering reversal; lateral displacement = double integral of "
        "ay from BOS (the ground-frame Y change is listed beside it). Criteria: |r(COS + 1.000 s)| "
        "<= 35 %, |r(COS + 1.750 s)| <= 20 % of that peak (which must exist); displacement at "
        "BOS + 1.07 s >= 1.83 m from 5A; no spin (peak |beta| < 15 deg). ay is the body-frame "
        "acceleration at the CG, so no roll correction is needed; "
        "sensor offsets are zero in simulation.\n\n";
  md += Fmvss126SisMarkdown(fmvss) + "\n";
  md +=
      "| controller | A (deg) | runs | PASS | FAIL | verdict | first failure | amplitudes failing "
      "|\n|---|---:|---:|---:|---:|---|---|---|\n";
  for (const SuiteControllerResult& c : result.controllers) {
    std::string failing;
    for (const SwdRun& r : c.fmvss126.runs) {
      if (r.figures.pass) continue;
      failing += (failing.empty() ? "" : ", ") + FixedOrDash(r.multiple, 2) + "A " +
                 (r.direction < 0 ? "L" : "R");
    }
    md += "| " + c.label + " | " + FixedOrDash(c.fmvss126.a_deg, 1) + " | " +
          std::to_string(c.fmvss126.runs.size()) + " | " + std::to_string(c.fmvss126.passed()) +
          " | " + std::to_string(c.fmvss126.failed()) + " | " +
          (c.fmvss126.compliant() ? "**COMPLIANT**" : "**NOT COMPLIANT**") + " | " +
          MarkdownCell(FirstFailureText(c.fmvss126.first_failure())) + " | " +
          MarkdownCell(c.fmvss126.error.empty() ? failing : c.fmvss126.error) + " |\n";
  }
  md +=
      "\nVerdict: COMPLIANT iff A was determined and every run from 1.5A in 0.5A steps up to the "
      "larger of 6.5A and 270 deg (300 deg cap) exists in both directions and passes; a run "
      "passes when it completes without a spin (peak |beta| < " +
      FixedOrDash(fc.spin_beta_deg, 0) +
      " deg), its first yaw-rate peak after the reversal exists, |r(COS + 1.000 s)| and |r(COS + "
      "1.750 s)| are within the limits (a yaw rate swung through zero counts by its size) and, "
      "from 5A, the displacement is reached.\n";
  md +=
      "\nEvery run: [fmvss126/fmvss126_runs.csv](fmvss126/fmvss126_runs.csv) (SIS fits: "
      "[fmvss126/fmvss126_sis.csv](fmvss126/fmvss126_sis.csv)).\n\n";
  md += plot_link(ratio_plot.path) + plot_link(disp_plot.path) + plot_link(swd_yaw_plot.path) +
        plot_link(swd_steer_plot.path);
  for (const SuiteControllerResult& c : result.controllers) {
    md += "### FMVSS 126 runs: " + c.label + " (A = " + FixedOrDash(c.fmvss126.a_deg, 1) +
          " deg)\n\n";
    md += Fmvss126RunsMarkdown(c.fmvss126, fc) + "\n";
  }

  // 3. ISO 3888.
  const LaneChangeConfig& lc = options.lane_change;
  const PreviewDriverConfig& dc = lc.driver;
  md += "## 3. ISO 3888-1 double lane change and ISO 3888-2 obstacle avoidance\n\n";
  md += "Body (our assumption; Table 1 gives only the track): width W = track + 0.30 m = " +
        FixedOrDash(body.width_m, 2) + " m, overhangs " + FixedOrDash(body.front_overhang_m, 2) +
        " m ahead of "
        "the front axle and " +
        FixedOrDash(body.rear_overhang_m, 2) + " m behind the rear axle (length " +
        FixedOrDash(plant.wheelbase_m() + body.front_overhang_m + body.rear_overhang_m, 2) +
        " m). A cone is hit when a body corner, within a gated section, is beyond that section's "
        "boundary in that cone's share of it (cones every <= 3 m). ISO 3888-1: speed held "
        "throughout; ISO 3888-2: speed held up to the entry, then coasting. Driver: single-point "
        "preview (preview time " +
        FixedOrDash(dc.preview_time_s, 2) + " s, at least " + FixedOrDash(dc.min_preview_m, 1) +
        " m), path-curvature feed-forward " + FixedOrDash(dc.feedforward_time_s, 2) +
        " s ahead, course damping k_h = " + FixedOrDash(dc.heading_gain, 2) +
        ", inner yaw-rate loop k_r = " + FixedOrDash(dc.yaw_rate_gain_s, 2) + " s, steering lag " +
        FixedOrDash(dc.steer_lag_s, 2) +
        " s, following the lane centres joined by "
        "half-cosine blends across the free sections; it starts " +
        FixedOrDash(lc.run_up_m, 0) +
        " m before section 1. A run passes when no cone is hit, the rear of the body passes the "
        "track end and the car has not spun (|beta| > 15 deg) before it; stopping or spinning "
        "after the end does not count (ISO 3888-2 coasts). Highest entry speed passed: every " +
        FixedOrDash(lc.coarse_step_kmh, 0) + " km/h from " + FixedOrDash(lc.min_speed_kmh, 0) +
        " to " + FixedOrDash(lc.max_speed_kmh, 0) + " km/h, then every " +
        FixedOrDash(lc.resolution_kmh, 0) +
        " km/h between the highest passing one and the next; the highest speed passed of all "
        "(no monotonicity assumed; every speed tried is listed in the order tried: + pass, - "
        "fail). The numbers rate the car, its controller and this one "
        "fixed driver together; they are not a professional driver's figures.\n\n";
  for (const Track& t : tracks) md += TrackMarkdown(t) + "\n";
  md +=
      "| test | mu | controller | highest entry speed passed (km/h) | speeds tried |\n"
      "|---|---:|---|---:|---|\n";
  for (size_t part = 0; part < 2; ++part) {
    for (size_t mi = 0; mi < n_mu; ++mi) {
      for (const SuiteControllerResult& c : result.controllers) {
        const SpeedSearch& s = c.lane_change[part * n_mu + mi];
        std::string tried;
        for (const LaneChangeRun& r : s.runs) {
          tried += (tried.empty() ? "" : ", ") + FixedOrDash(r.entry_speed_kmh, 0) +
                   (r.passed ? " +"
                             : " - (" + Cones(r.cones.cones_hit) +
                                   (r.status == RunStatus::kCompleted
                                        ? std::string()
                                        : std::string(", ") + RunStatusName(r.status)) +
                                   ")");
        }
        md += std::string("| ") + PartShort(s.part) + " | " + FixedOrDash(s.mu, 2) + " | " +
              c.label + " | **" + SpeedText(s, lc) + "** | " + tried + " |\n";
      }
    }
  }
  md +=
      "\nEvery run: [iso3888/iso3888_runs.csv](iso3888/iso3888_runs.csv); summary: "
      "[iso3888/iso3888_searches.csv](iso3888/iso3888_searches.csv).\n\n";
  for (const PlotJob& p : plots) {
    if (p.path.compare(0, ldir.size(), ldir) == 0) md += plot_link(p.path);
  }

  // 4. ISO 7401 / ISO 4138.
  const Iso7401Config& sc = options.iso7401;
  const Iso4138Config& rc = options.iso4138;
  md += "## 4. ISO 7401 step steer and ISO 4138 understeer gradient\n\n";
  md += "ISO 4138: " + FixedOrDash(rc.speed_kmh, 0) + " km/h held, steering ramped at " +
        FixedOrDash(rc.rate_deg_per_s, 2) +
        " deg/s up to 2A; the steering-wheel angle gradient is the slope of "
        "steering against ay over " +
        FixedOrDash(rc.fit_low_mps2, 1) + " to " + FixedOrDash(rc.fit_high_mps2, 1) +
        " m/s^2; U = gradient / i_s - l / v^2 (deg of road-wheel angle per g; negative = "
        "oversteer). ISO 7401: " +
        FixedOrDash(sc.speed_kmh, 0) + " km/h held, steering ramped in " +
        FixedOrDash(sc.rise_s, 2) + " s to the angle that gives a steady-state ay of " +
        FixedOrDash(sc.target_ay_mps2, 1) + " m/s^2 (within " +
        FixedOrDash(sc.ay_tolerance_mps2, 2) +
        " m/s^2, rescaled from the ISO 4138 ramp's angle), held " + FixedOrDash(sc.hold_s, 1) +
        " s; steady state = mean over "
        "the last " +
        FixedOrDash(sc.steady_window_s, 1) +
        " s; times from the instant the steering "
        "reaches 50 % (response time: to 90 % of the steady state; peak time: to the first peak "
        "above it); drift = change of the response across the steady window, in % of it.\n\n";
  md +=
      "| controller | direction | U (deg/g) | steering gradient (deg/g) | Ackermann (deg/g) | "
      "R^2 | speed (km/h) | max ay (m/s^2) |\n|---|---|---:|---:|---:|---:|---:|---:|\n";
  for (const SuiteControllerResult& c : result.controllers) {
    for (const Iso4138Result& r : c.iso4138) {
      md += "| " + c.label + " | " + (r.direction < 0 ? "left" : "right") + " | " +
            (r.ok ? FixedOrDash(r.understeer_gradient_deg_per_g, 3) : "- (" + r.error + ")") +
            " | " + FixedOrDash(r.steer_gradient_deg_per_g, 2) + " | " +
            FixedOrDash(r.ackermann_gradient_deg_per_g, 2) + " | " +
            FixedOrDash(r.fit.r_squared, 5) + " | " + FixedOrDash(r.mean_speed_mps * 3.6, 1) +
            " | " + FixedOrDash(r.max_ay_mps2, 2) + " |\n";
    }
  }
  md +=
      "\n| controller | steering (deg) | runs | r_ss (deg/s) | r gain (1/s) | r response time (s) "
      "| "
      "r peak time (s) | r overshoot (%) | r drift (%) | ay_ss (m/s^2) | ay gain "
      "((m/s^2)/deg) | ay response time (s) | ay peak time (s) | ay overshoot (%) | ay drift "
      "(%) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const SuiteControllerResult& c : result.controllers) {
    const Iso7401Result& s = c.iso7401;
    md += "| " + c.label + " | " + FixedOrDash(s.amplitude_deg, 2) + " | " +
          std::to_string(s.runs) + " | " + FixedOrDash(s.yaw_rate.steady_value, 3) + " | " +
          FixedOrDash(s.yaw_rate.gain, 4) + " | " + FixedOrDash(s.yaw_rate.response_time_s, 3) +
          " | " + FixedOrDash(s.yaw_rate.peak_time_s, 3) + " | " +
          FixedOrDash(100.0 * s.yaw_rate.overshoot, 1) + " | " +
          FixedOrDash(100.0 * s.yaw_rate.steady_drift, 2) + " | " +
          FixedOrDash(s.ay.steady_value, 3) + " | " + FixedOrDash(s.ay.gain, 4) + " | " +
          FixedOrDash(s.ay.response_time_s, 3) + " | " + FixedOrDash(s.ay.peak_time_s, 3) + " | " +
          FixedOrDash(100.0 * s.ay.overshoot, 1) + " | " +
          FixedOrDash(100.0 * s.ay.steady_drift, 2) + " |\n";
    if (!s.yaw_rate.ok && !s.yaw_rate.error.empty()) {
      md += "| " + c.label + ": " + s.yaw_rate.error + " | | | | | | | | | | | | | | |\n";
    }
  }
  md +=
      "\nTables: [iso7401/iso7401_step.csv](iso7401/iso7401_step.csv), "
      "[iso7401/iso4138.csv](iso7401/iso4138.csv).\n\n";
  md += plot_link(ramp_plot.path) + plot_link(step_yaw.path) + plot_link(step_ay.path);
  write(out + "/suite_summary.json", SuiteSummaryJson(result, options));
  md +=
      "\nMachine-readable summary of every verdict above: "
      "[suite_summary.json](suite_summary.json).\n";
  write(out + "/report.md", md);
  return result;
}

std::string SuiteSummary(const SuiteResult& result, const SuiteOptions& options) {
  std::string s;
  char line[256];
  for (const SuiteControllerResult& c : result.controllers) {
    std::snprintf(line, sizeof line,
                  "FMVSS 126   %-16s A = %5.1f deg  %2d runs: %2d PASS, %2d FAIL, %s%s\n",
                  c.label.c_str(), c.fmvss126.a_deg, static_cast<int>(c.fmvss126.runs.size()),
                  c.fmvss126.passed(), c.fmvss126.failed(),
                  c.fmvss126.compliant() ? "COMPLIANT" : "NOT COMPLIANT",
                  c.fmvss126.error.empty() ? "" : ("  (" + c.fmvss126.error + ")").c_str());
    s += line;
  }
  const size_t n_mu = options.lane_change_mu.size();
  for (size_t part = 0; part < 2; ++part) {
    for (size_t mi = 0; mi < n_mu; ++mi) {
      for (const SuiteControllerResult& c : result.controllers) {
        const SpeedSearch& r = c.lane_change[part * n_mu + mi];
        std::snprintf(
            line, sizeof line, "%-11s %-16s mu = %.2f  highest entry speed passed %s km/h\n",
            PartShort(r.part), c.label.c_str(), r.mu, SpeedText(r, options.lane_change).c_str());
        s += line;
      }
    }
  }
  for (const SuiteControllerResult& c : result.controllers) {
    std::snprintf(line, sizeof line,
                  "ISO 4138    %-16s understeer gradient %+.3f deg/g (right), %+.3f deg/g (left)\n",
                  c.label.c_str(), c.iso4138[1].understeer_gradient_deg_per_g,
                  c.iso4138[0].understeer_gradient_deg_per_g);
    s += line;
    std::snprintf(
        line, sizeof line,
        "ISO 7401    %-16s yaw-rate response time %.3f s, overshoot %.1f %%, gain %.4f 1/s\n",
        c.label.c_str(), c.iso7401.yaw_rate.response_time_s, 100.0 * c.iso7401.yaw_rate.overshoot,
        c.iso7401.yaw_rate.gain);
    s += line;
  }
  return s;
}

}  // namespace yawlab
