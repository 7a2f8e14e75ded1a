#include <fmt/format.h>

#include <cmath>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "sim/io/run_outputs.h"
#include "validation/report_cells.h"
#include "validation/suite_writers.h"

namespace yawlab {
namespace {

void Write(const std::string& path, const std::string& content, std::vector<std::string>* files) {
  WriteFileAtomic(path, content);
  files->push_back(path);
}

std::string TraceCsvOf(const std::vector<TraceRow>& trace) {
  SimulationResult sim;
  sim.trace = trace;
  return TraceCsv(sim);
}

std::string SisCsv(const std::vector<Fmvss126Result>& fmvss) {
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
  return sis;
}

// One controller's sine-with-dwell figures against the amplitude, one direction's runs.
std::string SwdPlotDataCsv(const SuiteControllerResult& c, int direction) {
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
  return csv;
}

// iso3888_searches.csv and iso3888_runs.csv.
void WriteIso3888Tables(const SuiteResult& result, size_t n_mu, const std::string& dir,
                        std::vector<std::string>* files) {
  std::string searches = "test,mu,controller,highest_passed_kmh,passed_at_max,speeds_tried\n";
  std::string runs =
      "test,mu,controller,entry_speed_kmh,measured_entry_speed_kmh,exit_speed_kmh,status,"
      "cones_hit,max_excess_m,reached_end,passed,peak_abs_beta_deg,peak_abs_ay_mps2,"
      "max_abs_steer_sw_deg\n";
  ForEachLaneChangeSearch(
      result, n_mu, [&](const SuiteControllerResult& c, const SpeedSearch& s, size_t part) {
        std::string tried;
        for (const LaneChangeRun& r : s.runs) {
          tried += (tried.empty() ? "" : " ") + FixedOrDash(r.entry_speed_kmh, 0) +
                   (r.passed ? "+" : "-");
          runs += std::string(PartTag(s.part)) + "," + FormatCsvNumber(s.mu) + "," + c.label + "," +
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
      });
  Write(dir + "/iso3888_searches.csv", searches, files);
  Write(dir + "/iso3888_runs.csv", runs, files);
}

std::string Iso7401StepCsv(const SuiteResult& result) {
  std::string step =
      "controller,amplitude_sw_deg,status,yaw_rate_ss_degps,yaw_rate_gain_per_s,"
      "yaw_rate_response_time_s,yaw_rate_peak_time_s,yaw_rate_overshoot_pct,yaw_rate_drift_pct,"
      "ay_ss_mps2,ay_gain_mps2_per_deg,ay_response_time_s,ay_peak_time_s,ay_overshoot_pct,"
      "ay_drift_pct,steady_speed_kmh,runs,note\n";
  for (const SuiteControllerResult& c : result.controllers) {
    const Iso7401Result& s = c.iso7401;
    step += c.label + "," + FormatCsvNumber(s.amplitude_deg) + "," + RunStatusName(s.status) + "," +
            FormatCsvNumber(s.yaw_rate.steady_value) + "," + FormatCsvNumber(s.yaw_rate.gain) +
            "," + FormatCsvNumber(s.yaw_rate.response_time_s) + "," +
            FormatCsvNumber(s.yaw_rate.peak_time_s) + "," +
            FormatCsvNumber(100.0 * s.yaw_rate.overshoot) + "," +
            FormatCsvNumber(100.0 * s.yaw_rate.steady_drift) + "," +
            FormatCsvNumber(s.ay.steady_value) + "," + FormatCsvNumber(s.ay.gain) + "," +
            FormatCsvNumber(s.ay.response_time_s) + "," + FormatCsvNumber(s.ay.peak_time_s) + "," +
            FormatCsvNumber(100.0 * s.ay.overshoot) + "," +
            FormatCsvNumber(100.0 * s.ay.steady_drift) + "," + FormatCsvNumber(s.steady_speed_kmh) +
            "," + std::to_string(s.runs) + "," + CsvText(s.yaw_rate.error) + "\n";
  }
  return step;
}

std::string Iso4138Csv(const SuiteResult& result) {
  std::string ramp =
      "controller,direction,status,understeer_gradient_deg_per_g,steer_gradient_deg_per_g,"
      "ackermann_gradient_deg_per_g,r_squared,samples,mean_speed_kmh,max_ay_mps2,"
      "steer_at_target_ay_deg,error\n";
  for (const SuiteControllerResult& c : result.controllers) {
    for (const Iso4138Result& r : c.iso4138) {
      ramp += c.label + "," + (r.direction < 0 ? "left" : "right") + "," + RunStatusName(r.status) +
              "," + FormatCsvNumber(r.understeer_gradient_deg_per_g) + "," +
              FormatCsvNumber(r.steer_gradient_deg_per_g) + "," +
              FormatCsvNumber(r.ackermann_gradient_deg_per_g) + "," +
              FormatCsvNumber(r.fit.r_squared) + "," + std::to_string(r.fit.n) + "," +
              FormatCsvNumber(r.mean_speed_mps * 3.6) + "," + FormatCsvNumber(r.max_ay_mps2) + "," +
              FormatCsvNumber(r.steer_at_target_ay_deg) + "," + CsvText(r.error) + "\n";
    }
  }
  return ramp;
}

}  // namespace

const char* PartTag(Iso3888Part part) {
  return part == Iso3888Part::kDoubleLaneChange ? "iso3888_1" : "iso3888_2";
}

const char* PartShort(Iso3888Part part) {
  return part == Iso3888Part::kDoubleLaneChange ? "ISO 3888-1" : "ISO 3888-2";
}

std::string Cones(int n) { return std::to_string(n) + (n == 1 ? " cone" : " cones"); }

std::string SpeedText(const SpeedSearch& s, const LaneChangeConfig& c) {
  if (s.passed_at_max) return ">= " + FixedOrDash(c.max_speed_kmh, 0);
  if (!std::isfinite(s.highest_passed_kmh)) return "< " + FixedOrDash(c.min_speed_kmh, 0);
  return FixedOrDash(s.highest_passed_kmh, 0);
}

std::string SwdPlotDataPath(const std::string& dir, const std::string& label, int direction) {
  return dir + "/plotdata/" + label + (direction < 0 ? "_left" : "_right") + ".csv";
}

std::string SwdTracePath(const std::string& dir, const std::string& label, const SwdRun& run) {
  return dir + "/traces/" +
         fmt::format("{}_{}_{:.1f}deg", label, run.direction < 0 ? "left" : "right",
                     run.amplitude_deg) +
         ".csv";
}

std::string ConesPath(const std::string& dir, Iso3888Part part) {
  return dir + "/cones_" + PartTag(part) + ".csv";
}

std::string LaneChangeStem(const SpeedSearch& s, const std::string& label) {
  return std::string(PartTag(s.part)) + "_mu" + TrimmedFixed(s.mu, 2) + "_" + label;
}

std::string LaneChangePathCsv(const std::string& dir, const std::string& stem,
                              const LaneChangeRun& run) {
  return dir + "/paths/" + stem + "_" + FixedOrDash(run.entry_speed_kmh, 0) + "kmh.csv";
}

std::string StepTracePath(const std::string& dir, const std::string& label) {
  return dir + "/traces/" + label + "_step.csv";
}

std::string RampTracePath(const std::string& dir, const std::string& label) {
  return dir + "/traces/" + label + "_ramp_right.csv";
}

LaneChangeLayout MakeLaneChangeLayout(const Scenario& base, const LaneChangeConfig& config) {
  LaneChangeLayout layout;
  layout.plant = base.Plant();
  layout.body = DefaultBody(layout.plant);
  for (Iso3888Part part : {Iso3888Part::kDoubleLaneChange, Iso3888Part::kObstacleAvoidance}) {
    layout.tracks.push_back(
        MakeIso3888Track(part, layout.body.width_m, config.run_up_m, config.convention));
  }
  return layout;
}

void WriteFmvss126Csv(const SuiteResult& result, const std::string& dir,
                      std::vector<std::string>* files) {
  EnsureDirectory(dir + "/plotdata");
  EnsureDirectory(dir + "/traces");
  std::vector<Fmvss126Result> fmvss;
  for (const SuiteControllerResult& c : result.controllers) fmvss.push_back(c.fmvss126);
  Write(dir + "/fmvss126_runs.csv", Fmvss126RunsCsv(fmvss), files);
  Write(dir + "/fmvss126_sis.csv", SisCsv(fmvss), files);
  for (const SuiteControllerResult& c : result.controllers) {
    for (int direction : {-1, 1}) {
      Write(SwdPlotDataPath(dir, c.label, direction), SwdPlotDataCsv(c, direction), files);
    }
    for (const SwdRun& r : c.fmvss126.runs) {
      if (!r.trace.empty()) Write(SwdTracePath(dir, c.label, r), TraceCsvOf(r.trace), files);
    }
  }
}

void WriteIso3888Csv(const SuiteResult& result, const SuiteOptions& options,
                     const LaneChangeLayout& layout, const std::string& dir,
                     std::vector<std::string>* files) {
  EnsureDirectory(dir + "/paths");
  for (const Track& track : layout.tracks) {
    Write(ConesPath(dir, track.part), TrackConesCsv(track), files);
  }
  const size_t n_mu = options.lane_change_mu.size();
  WriteIso3888Tables(result, n_mu, dir, files);
  ForEachLaneChangeSearch(result, n_mu,
                          [&](const SuiteControllerResult& c, const SpeedSearch& s, size_t part) {
                            const std::string stem = LaneChangeStem(s, c.label);
                            for (const LaneChangeRun* r : {&s.best, &s.first_fail}) {
                              if (r->trace.empty()) continue;
                              Write(LaneChangePathCsv(dir, stem, *r),
                                    BodyPathCsv(r->trace, layout.plant, layout.body), files);
                            }
                          });
}

void WriteIso7401Csv(const SuiteResult& result, const std::string& dir,
                     std::vector<std::string>* files) {
  EnsureDirectory(dir + "/traces");
  Write(dir + "/iso7401_step.csv", Iso7401StepCsv(result), files);
  Write(dir + "/iso4138.csv", Iso4138Csv(result), files);
  for (const SuiteControllerResult& c : result.controllers) {
    if (!c.iso7401.trace.empty()) {
      Write(StepTracePath(dir, c.label), TraceCsvOf(c.iso7401.trace), files);
    }
    if (!c.iso4138[1].trace.empty()) {
      Write(RampTracePath(dir, c.label), TraceCsvOf(c.iso4138[1].trace), files);
    }
  }
}

}  // namespace yawlab
