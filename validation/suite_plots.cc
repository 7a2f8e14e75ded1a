#include <fmt/format.h>

#include "model/units.h"
#include "tuning/parallel_map.h"
#include "validation/report_cells.h"
#include "validation/suite_writers.h"

namespace yawlab {
namespace {

PlotJob MakePlotJob(std::string path, std::string title, std::string x_label, std::string y_label) {
  PlotJob job;
  job.path = std::move(path);
  job.spec.title = std::move(title);
  job.spec.x_label = std::move(x_label);
  job.spec.y_label = std::move(y_label);
  return job;
}

// The ratios and displacements against the amplitude, and the kept traces.
void AddFmvss126Plots(const SuiteResult& result, const std::string& dir, SuitePlots* plots) {
  PlotJob ratio_plot =
      MakePlotJob(dir + "/fmvss126_yaw_rate_ratios.png",
                  "FMVSS 126: yaw rate after COS as a share of the first peak after reversal",
                  "steering-wheel amplitude (deg)", "yaw-rate ratio (%)");
  ratio_plot.spec.extra_commands = {
      "set yrange [-20:120]",
      "set arrow from graph 0, first 35 to graph 1, first 35 nohead dt 2 lc rgb 'black'",
      "set arrow from graph 0, first 20 to graph 1, first 20 nohead dt 3 lc rgb 'black'",
      "set label 'limit COS+1.000 s (35 %)' at graph 0.01, first 38",
      "set label 'limit COS+1.750 s (20 %)' at graph 0.01, first 16"};
  PlotJob disp_plot =
      MakePlotJob(dir + "/fmvss126_lateral_displacement.png",
                  "FMVSS 126: lateral displacement at BOS + 1.07 s (double integral of ay)",
                  "amplitude (multiples of A)", "lateral displacement (m)");
  disp_plot.spec.extra_commands = {
      "set arrow from graph 0, first 1.83 to graph 1, first 1.83 nohead dt 2 lc rgb 'black'",
      "set arrow from first 5, graph 0 to first 5, graph 1 nohead dt 3 lc rgb 'black'",
      "set label '1.83 m from 5A' at first 5.1, first 1.9"};
  PlotJob swd_yaw_plot =
      MakePlotJob(dir + "/fmvss126_yaw_rate_traces.png",
                  "FMVSS 126: yaw rate of left runs near 5A and at the final amplitude", "t (s)",
                  "yaw rate (deg/s)");
  PlotJob swd_steer_plot = MakePlotJob(dir + "/fmvss126_steering_traces.png",
                                       "FMVSS 126: steering-wheel angle of the same runs", "t (s)",
                                       "steering-wheel angle (deg)");
  for (const SuiteControllerResult& c : result.controllers) {
    for (int direction : {-1, 1}) {
      const std::string path = SwdPlotDataPath(dir, c.label, direction);
      const std::string dir_text = direction < 0 ? " left" : " right";
      const std::string point = direction < 0 ? "linespoints pt 7" : "linespoints pt 6 dt 2";
      ratio_plot.spec.series.push_back({path, "amplitude_sw_deg", "ratio_1000_pct",
                                        c.label + dir_text + " COS+1.000", 1.0, point});
      ratio_plot.spec.series.push_back({path, "amplitude_sw_deg", "ratio_1750_pct",
                                        c.label + dir_text + " COS+1.750", 1.0, point});
      disp_plot.spec.series.push_back(
          {path, "amplitude_multiple", "lateral_displacement_m", c.label + dir_text, 1.0, point});
    }
    for (const SwdRun& r : c.fmvss126.runs) {
      if (r.trace.empty()) continue;
      const std::string path = SwdTracePath(dir, c.label, r);
      const std::string label =
          fmt::format("{} {:.2f}A ({:.0f} deg)", c.label, r.multiple, r.amplitude_deg);
      swd_yaw_plot.spec.series.push_back({path, "t_s", "yaw_rate_radps", label, kRadToDeg});
      swd_steer_plot.spec.series.push_back({path, "t_s", "steer_sw_deg", label, 1.0});
    }
  }
  for (const PlotJob* job : {&ratio_plot, &disp_plot, &swd_yaw_plot, &swd_steer_plot}) {
    plots->jobs.push_back(*job);
    plots->fmvss126.push_back(job->path);
  }
}

// One plot per test, friction and controller: the cones, the highest pass and the first fail.
void AddIso3888Plots(const SuiteResult& result, const SuiteOptions& options,
                     const LaneChangeLayout& layout, const std::string& dir, SuitePlots* plots) {
  const size_t n_mu = options.lane_change_mu.size();
  ForEachLaneChangeSearch(
      result, n_mu, [&](const SuiteControllerResult& c, const SpeedSearch& s, size_t part) {
        const std::string stem = LaneChangeStem(s, c.label);
        PlotJob job =
            MakePlotJob(dir + "/" + stem + ".png",
                        std::string(PartShort(s.part)) + ", mu = " + FixedOrDash(s.mu, 2) + ", " +
                            c.label + ": highest pass and first fail",
                        "x (m)", "lateral position (m, positive to the left)");
        const Track& track = layout.tracks[part];
        job.spec.extra_commands = {"set xrange [" + FixedOrDash(track.start_x_m - 10.0, 0) + ":" +
                                       FixedOrDash(track.end_x_m() + 30.0, 0) + "]",
                                   "set yrange [-2.5:6.5]"};
        job.spec.series.push_back({ConesPath(dir, s.part), "x_m", "y_m", "cones", -1.0,
                                   "points pt 7 ps 0.8 lc rgb 'orange'"});
        for (const LaneChangeRun* r : {&s.best, &s.first_fail}) {
          if (r->trace.empty()) continue;
          const bool pass = r == &s.best;
          const std::string path = LaneChangePathCsv(dir, stem, *r);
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
        plots->iso3888.push_back(job.path);
        plots->jobs.push_back(std::move(job));
      });
}

// The step responses and the ramp's steering against ay.
void AddIso7401Plots(const SuiteResult& result, const std::string& dir, SuitePlots* plots) {
  PlotJob step_yaw = MakePlotJob(dir + "/iso7401_yaw_rate.png", "ISO 7401 step steer: yaw rate",
                                 "t (s)", "yaw rate (deg/s)");
  PlotJob step_ay = MakePlotJob(dir + "/iso7401_lateral_acceleration.png",
                                "ISO 7401 step steer: lateral acceleration", "t (s)", "ay (m/s^2)");
  PlotJob ramp_plot = MakePlotJob(dir + "/iso4138_steer_vs_ay.png",
                                  "ISO 4138 slow ramp at 80 km/h: steering-wheel angle against ay",
                                  "ay (m/s^2)", "steering-wheel angle (deg)");
  for (const SuiteControllerResult& c : result.controllers) {
    if (!c.iso7401.trace.empty()) {
      const std::string path = StepTracePath(dir, c.label);
      step_yaw.spec.series.push_back({path, "t_s", "yaw_rate_radps", c.label, kRadToDeg});
      step_ay.spec.series.push_back({path, "t_s", "ay_mps2", c.label, 1.0});
    }
    if (!c.iso4138[1].trace.empty()) {
      ramp_plot.spec.series.push_back(
          {RampTracePath(dir, c.label), "ay_mps2", "steer_sw_deg", c.label, 1.0});
    }
  }
  plots->jobs.push_back(step_yaw);
  plots->jobs.push_back(step_ay);
  plots->jobs.push_back(ramp_plot);
  plots->iso7401 = {ramp_plot.path, step_yaw.path, step_ay.path};
}

}  // namespace

SuitePlots MakeSuitePlots(const SuiteResult& result, const SuiteOptions& options,
                          const LaneChangeLayout& layout) {
  SuitePlots plots;
  AddFmvss126Plots(result, options.out_dir + "/fmvss126", &plots);
  AddIso3888Plots(result, options, layout, options.out_dir + "/iso3888", &plots);
  AddIso7401Plots(result, options.out_dir + "/iso7401", &plots);
  return plots;
}

void DrawPlots(const std::vector<PlotJob>& plots, int jobs, SuiteResult* result) {
  std::vector<std::string> errors(plots.size());
  std::vector<char> ok(plots.size(), 0);  // not vector<bool>: each thread sets its own element
  ParallelFor(jobs, plots.size(),
              [&](size_t i) { ok[i] = RenderPlot(plots[i].spec, plots[i].path, &errors[i]); });
  for (size_t i = 0; i < plots.size(); ++i) {
    if (ok[i]) {
      result->files.push_back(plots[i].path);
    } else {
      result->warnings.push_back(errors[i]);
    }
  }
}

}  // namespace yawlab
