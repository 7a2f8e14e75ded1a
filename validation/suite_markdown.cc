#include "model/io/csv.h"
#include "model/io/table.h"
#include "validation/report_cells.h"
#include "validation/suite_writers.h"

namespace yawlab {
namespace {

struct ReportContext {
  const SuiteResult& result;
  const SuiteOptions& options;
  const SuiteInputs& inputs;
  const LaneChangeLayout& layout;
  const SuitePlots& plots;

  // The Markdown image of a plot that was drawn, "" for one that was not (or without plots).
  std::string PlotLink(const std::string& path) const;
};

std::string Relative(const std::string& path, const std::string& out_dir) {
  return path.compare(0, out_dir.size() + 1, out_dir + "/") == 0 ? path.substr(out_dir.size() + 1)
                                                                 : path;
}

std::string ReportContext::PlotLink(const std::string& path) const {
  if (!options.plots) return std::string();
  for (const PlotJob& p : plots.jobs) {
    if (p.path != path) continue;
    bool drawn = false;
    for (const std::string& f : result.files) drawn = drawn || f == path;
    if (!drawn) return std::string();
  }
  const std::string rel = Relative(path, options.out_dir);
  return "![" + rel + "](" + rel + ")\n\n";
}

std::string FirstFailureText(const Fmvss126Failure& f) {
  if (!f.any) return "-";
  if (f.direction == 0) return f.reason;
  return FixedOrDash(f.multiple, 2) + "A " + (f.direction < 0 ? "left" : "right") + " (" +
         FixedOrDash(f.amplitude_deg, 1) + " deg): " + f.reason;
}

// The title, how to reproduce the report, its inputs and contents.
std::string Header(const ReportContext& ctx) {
  const SuiteResult& result = ctx.result;
  const SuiteOptions& options = ctx.options;
  const ControllerSpec& tested = ctx.inputs.tested;
  const std::string& base_file = ctx.inputs.base_file;
  const Scenario& base = ctx.inputs.base;
  const std::vector<std::string>& paper_files = ctx.inputs.paper_files;
  std::string md;
  md += "# yawlab suite: " + result.controllers.back().label + " against the uncontrolled car\n\n";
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
  return md;
}

// 1. The paper's scenarios (RunComparison's table and plots).
std::string PaperSection(const ReportContext& ctx) {
  std::string md;
  md += "## 1. The paper's scenarios\n\nFull output: [paper/report.md](paper/report.md).\n\n";
  md += ComparisonMarkdown(ctx.result.paper) + "\n";
  for (const std::string& png : ctx.result.paper.plot_files) {
    const std::string rel = Relative(png, ctx.options.out_dir);
    md += "![" + rel + "](" + rel + ")\n";
  }
  md += "\n";
  return md;
}

// 2. FMVSS 126: the SIS fits, the verdicts, every run.
std::string Fmvss126Section(const ReportContext& ctx) {
  const SuiteResult& result = ctx.result;
  const SuiteOptions& options = ctx.options;
  const Scenario& base = ctx.inputs.base;
  std::vector<Fmvss126Result> fmvss;
  for (const SuiteControllerResult& c : result.controllers) fmvss.push_back(c.fmvss126);
  std::string md;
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
  Table summary({{"controller"},
                 {"A (deg)", Align::kRight},
                 {"runs", Align::kRight},
                 {"PASS", Align::kRight},
                 {"FAIL", Align::kRight},
                 {"verdict"},
                 {"first failure"},
                 {"amplitudes failing"}});
  for (const SuiteControllerResult& c : result.controllers) {
    std::string failing;
    for (const SwdRun& r : c.fmvss126.runs) {
      if (r.figures.pass) continue;
      failing += (failing.empty() ? "" : ", ") + FixedOrDash(r.multiple, 2) + "A " +
                 (r.direction < 0 ? "L" : "R");
    }
    summary.Row({c.label, FixedOrDash(c.fmvss126.a_deg, 1), std::to_string(c.fmvss126.runs.size()),
                 std::to_string(c.fmvss126.passed()), std::to_string(c.fmvss126.failed()),
                 c.fmvss126.compliant() ? "**COMPLIANT**" : "**NOT COMPLIANT**",
                 MarkdownCell(FirstFailureText(c.fmvss126.first_failure())),
                 MarkdownCell(c.fmvss126.error.empty() ? failing : c.fmvss126.error)});
  }
  md += summary.Markdown();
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
  for (const std::string& png : ctx.plots.fmvss126) md += ctx.PlotLink(png);
  for (const SuiteControllerResult& c : result.controllers) {
    md += "### FMVSS 126 runs: " + c.label + " (A = " + FixedOrDash(c.fmvss126.a_deg, 1) +
          " deg)\n\n";
    md += Fmvss126RunsMarkdown(c.fmvss126, fc) + "\n";
  }
  return md;
}

// The lane-change driver, in words, with its settings.
std::string DriverText(const LaneChangeConfig& lc) {
  if (lc.driver_kind == LaneChangeDriver::kLqPreview) {
    const LqPreviewDriverConfig& q = lc.lq_driver;
    return "linear-quadratic preview tracker on the car's linear single-track model (sample " +
           FixedOrDash(q.sample_time_s, 2) + " s, preview " + FixedOrDash(q.preview_time_s, 2) +
           " s, steering weight " + FixedOrDash(q.steer_weight_per_rad2, 2) +
           " per rad^2 of road wheel against 1 per m^2 of lateral error, heading time " +
           FixedOrDash(q.heading_time_s, 2) + " s, steering lag " + FixedOrDash(q.steer_lag_s, 2) +
           " s), following the smoothest line that keeps the body " +
           FixedOrDash(lc.line.clearance_m, 2) + " m inside every gate";
  }
  const PreviewDriverConfig& dc = lc.driver;
  return "single-point preview (preview time " + FixedOrDash(dc.preview_time_s, 2) +
         " s, at least " + FixedOrDash(dc.min_preview_m, 1) + " m), path-curvature feed-forward " +
         FixedOrDash(dc.feedforward_time_s, 2) +
         " s ahead, course damping k_h = " + FixedOrDash(dc.heading_gain, 2) +
         ", inner yaw-rate loop k_r = " + FixedOrDash(dc.yaw_rate_gain_s, 2) + " s, steering lag " +
         FixedOrDash(dc.steer_lag_s, 2) +
         " s, following the lane centres joined by half-cosine blends across the free sections";
}

// 3. ISO 3888-1 and -2: the body, the driver, the tracks, the speed searches.
std::string Iso3888Section(const ReportContext& ctx) {
  const SuiteResult& result = ctx.result;
  const SuiteOptions& options = ctx.options;
  const BodyGeometry& body = ctx.layout.body;
  const VehicleParamsd& plant = ctx.layout.plant;
  const std::vector<Track>& tracks = ctx.layout.tracks;
  const size_t n_mu = options.lane_change_mu.size();
  std::string md;
  const LaneChangeConfig& lc = options.lane_change;
  md += "## 3. ISO 3888-1 double lane change and ISO 3888-2 obstacle avoidance\n\n";
  md += "Body (our assumption; Table 1 gives only the track): width W = track + 0.30 m = " +
        FixedOrDash(body.width_m, 2) + " m, overhangs " + FixedOrDash(body.front_overhang_m, 2) +
        " m ahead of "
        "the front axle and " +
        FixedOrDash(body.rear_overhang_m, 2) + " m behind the rear axle (length " +
        FixedOrDash(plant.wheelbase_m() + body.front_overhang_m + body.rear_overhang_m, 2) +
        " m). A cone is hit when a body corner, within a gated section, is beyond that section's "
        "boundary in that cone's share of it (cones every <= 3 m). ISO 3888-1: speed held "
        "throughout; ISO 3888-2: speed held up to the entry, then coasting. Driver: " +
        DriverText(lc) + "; it starts " + FixedOrDash(lc.run_up_m, 0) +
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
  Table searches({{"test"},
                  {"mu", Align::kRight},
                  {"controller"},
                  {"highest entry speed passed (km/h)", Align::kRight},
                  {"speeds tried"}});
  ForEachLaneChangeSearch(
      result, n_mu, [&](const SuiteControllerResult& c, const SpeedSearch& s, size_t part) {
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
        searches.Row({PartShort(s.part), FixedOrDash(s.mu, 2), c.label,
                      "**" + SpeedText(s, lc) + "**", tried});
      });
  md += searches.Markdown();
  md +=
      "\nEvery run: [iso3888/iso3888_runs.csv](iso3888/iso3888_runs.csv); summary: "
      "[iso3888/iso3888_searches.csv](iso3888/iso3888_searches.csv).\n\n";
  for (const std::string& png : ctx.plots.iso3888) md += ctx.PlotLink(png);
  return md;
}

// 4. ISO 7401 and ISO 4138: the understeer gradients and the step responses.
std::string Iso7401Section(const ReportContext& ctx) {
  const SuiteResult& result = ctx.result;
  const SuiteOptions& options = ctx.options;
  std::string md;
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
  Table gradients({{"controller"},
                   {"direction"},
                   {"U (deg/g)", Align::kRight},
                   {"steering gradient (deg/g)", Align::kRight},
                   {"Ackermann (deg/g)", Align::kRight},
                   {"R^2", Align::kRight},
                   {"speed (km/h)", Align::kRight},
                   {"max ay (m/s^2)", Align::kRight}});
  for (const SuiteControllerResult& c : result.controllers) {
    for (const Iso4138Result& r : c.iso4138) {
      gradients.Row({c.label, r.direction < 0 ? "left" : "right",
                     r.ok ? FixedOrDash(r.understeer_gradient_deg_per_g, 3) : "- (" + r.error + ")",
                     FixedOrDash(r.steer_gradient_deg_per_g, 2),
                     FixedOrDash(r.ackermann_gradient_deg_per_g, 2),
                     FixedOrDash(r.fit.r_squared, 5), FixedOrDash(r.mean_speed_mps * 3.6, 1),
                     FixedOrDash(r.max_ay_mps2, 2)});
    }
  }
  md += gradients.Markdown();
  std::vector<TableColumn> step_columns = {{"controller"}};
  for (const char* title :
       {"steering (deg)", "runs", "r_ss (deg/s)", "r gain (1/s)", "r response time (s)",
        "r peak time (s)", "r overshoot (%)", "r drift (%)", "ay_ss (m/s^2)",
        "ay gain ((m/s^2)/deg)", "ay response time (s)", "ay peak time (s)", "ay overshoot (%)",
        "ay drift (%)"}) {
    step_columns.push_back({title, Align::kRight});
  }
  Table steps(step_columns);
  for (const SuiteControllerResult& c : result.controllers) {
    const Iso7401Result& s = c.iso7401;
    steps.Row({c.label, FixedOrDash(s.amplitude_deg, 2), std::to_string(s.runs),
               FixedOrDash(s.yaw_rate.steady_value, 3), FixedOrDash(s.yaw_rate.gain, 4),
               FixedOrDash(s.yaw_rate.response_time_s, 3), FixedOrDash(s.yaw_rate.peak_time_s, 3),
               FixedOrDash(100.0 * s.yaw_rate.overshoot, 1),
               FixedOrDash(100.0 * s.yaw_rate.steady_drift, 2), FixedOrDash(s.ay.steady_value, 3),
               FixedOrDash(s.ay.gain, 4), FixedOrDash(s.ay.response_time_s, 3),
               FixedOrDash(s.ay.peak_time_s, 3), FixedOrDash(100.0 * s.ay.overshoot, 1),
               FixedOrDash(100.0 * s.ay.steady_drift, 2)});
    if (!s.yaw_rate.ok && !s.yaw_rate.error.empty()) {
      std::vector<std::string> error_row(step_columns.size());
      error_row[0] = c.label + ": " + s.yaw_rate.error;
      steps.Row(error_row);
    }
  }
  md += "\n" + steps.Markdown();
  md +=
      "\nTables: [iso7401/iso7401_step.csv](iso7401/iso7401_step.csv), "
      "[iso7401/iso4138.csv](iso7401/iso4138.csv).\n\n";
  for (const std::string& png : ctx.plots.iso7401) md += ctx.PlotLink(png);
  return md;
}

}  // namespace

std::string SuiteMarkdown(const SuiteResult& result, const SuiteOptions& options,
                          const SuiteInputs& inputs, const LaneChangeLayout& layout,
                          const SuitePlots& plots) {
  const ReportContext ctx{result, options, inputs, layout, plots};
  std::string md = Header(ctx) + PaperSection(ctx) + Fmvss126Section(ctx) + Iso3888Section(ctx) +
                   Iso7401Section(ctx);
  md +=
      "\nMachine-readable summary of every verdict above: "
      "[suite_summary.json](suite_summary.json).\n";
  return md;
}

}  // namespace yawlab
