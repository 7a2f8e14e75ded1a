#include "validation/comparison.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "sim/io/run_outputs.h"
#include "validation/plot.h"
#include "validation/report_cells.h"

namespace yawlab {
namespace {

std::string Verdict(const ComparisonRun& r) {
  if (r.status == RunStatus::kDiverged) return "diverged";
  return r.metrics.spun ? "spun" : "stable";
}

}  // namespace

ComparisonResult RunComparison(const std::vector<Scenario>& scenarios,
                               const std::vector<ControllerSpec>& controllers,
                               const std::string& out_dir, bool plots,
                               const std::string& command_line) {
  ComparisonResult result;
  EnsureDirectory(out_dir);
  // Unique folder names for the controllers.
  std::vector<std::string> labels;
  std::set<std::string> used;
  for (const ControllerSpec& c : controllers) {
    std::string label = c.name;
    for (int k = 2; used.count(label); ++k) label = c.name + "_" + std::to_string(k);
    used.insert(label);
    labels.push_back(label);
  }
  std::string report = "# yawlab comparison\n\nReproduce with:\n\n    " + command_line + "\n\n";
  for (const Scenario& scenario : scenarios) {
    std::vector<std::pair<std::string, std::string>> traces;
    for (size_t i = 0; i < controllers.size(); ++i) {
      SimulationOptions options;
      options.actuator_limits = controllers[i].limits;
      const std::unique_ptr<Controller> controller = MakeController(controllers[i]);
      SimulationResult run = Simulate(scenario, controller.get(), options);
      run.controller_name = labels[i];
      const std::string dir = out_dir + "/" + scenario.name + "/" + labels[i];
      WriteRunOutputs(dir, run, scenario);
      traces.emplace_back(labels[i], dir + "/trace.csv");
      result.runs.push_back({scenario.name, labels[i], run.status, run.message, run.metrics});
    }
    report += "## " + scenario.name + "\n\n" + scenario.description + "\n\n";
    if (plots) {
      const std::string dir = out_dir + "/" + scenario.name;
      const std::vector<std::string> pngs =
          RenderStandardPlots(traces, dir, scenario.name + ": ", /*with_coordination=*/true,
                              ScenarioPhasePlane(scenario), &result.warnings);
      for (const std::string& png : pngs) {
        result.plot_files.push_back(png);
        const std::string rel = png.substr(out_dir.size() + 1);
        report += "![" + rel + "](" + rel + ")\n\n";
      }
    }
  }
  const std::string md = ComparisonMarkdown(result);
  report += "## Metrics\n\n" + md;
  WriteFileAtomic(out_dir + "/comparison.md", md);
  WriteFileAtomic(out_dir + "/comparison.csv", ComparisonCsv(result));
  WriteFileAtomic(out_dir + "/report.md", report);
  return result;
}

std::string ComparisonTable(const ComparisonResult& result) {
  // The name columns are as wide as their longest entry, at least 16 and 15 characters.
  int sw = 16, cw = 15;
  for (const ComparisonRun& r : result.runs) {
    sw = std::max(sw, static_cast<int>(r.scenario.size()));
    cw = std::max(cw, static_cast<int>(r.controller.size()));
  }
  const auto row = [&](const std::string& scenario, const std::string& controller,
                       const char* status, const std::string& verdict, const std::string& beta,
                       const std::string& rms, const std::string& ay, const std::string& brake,
                       const std::string& afs, const std::string& dv) {
    return fmt::format("{:<{}} {:<{}} {:<9} {:<8} {:>9} {:>10} {:>8} {:>10} {:>8} {:>7}\n",
                       scenario, sw, controller, cw, status, verdict, beta, rms, ay, brake, afs,
                       dv);
  };
  std::string out = row("scenario", "controller", "status", "verdict", "peak|b|", "r RMS err",
                        "peak ay", "brake N*m*s", "AFS r*s", "dv m/s");
  out += row("", "", "", "", "rad", "rad/s", "m/s^2", "", "", "");
  for (const ComparisonRun& r : result.runs) {
    const Metrics& m = r.metrics;
    out += row(r.scenario, r.controller, RunStatusName(r.status), Verdict(r),
               FixedOrDash(m.peak_abs_beta_rad, 4), FixedOrDash(m.yaw_rate_rms_error_radps, 4),
               FixedOrDash(m.peak_abs_ay_mps2, 2), FixedOrDash(m.brake_effort_Nms, 0),
               FixedOrDash(m.afs_effort_rad_s, 4), FixedOrDash(m.speed_loss_mps, 2));
  }
  return out;
}

std::string ComparisonMarkdown(const ComparisonResult& result) {
  std::string out = "| scenario | controller | status | verdict |";
  std::string rule = "|---|---|---|---|";
  if (result.runs.empty()) return out + "\n" + rule + "\n";
  result.runs.front().metrics.VisitNumbers([&](const char* name, double) {
    out += std::string(" ") + name + " |";
    rule += "---:|";
  });
  out += "\n" + rule + "\n";
  for (const ComparisonRun& r : result.runs) {
    out += "| " + r.scenario + " | " + r.controller + " | " + RunStatusName(r.status) + " | " +
           Verdict(r) + " |";
    r.metrics.VisitNumbers([&](const char*, double v) {
      out += " " + (std::isfinite(v) ? FormatCsvNumber(v) : std::string("-")) + " |";
    });
    out += "\n";
  }
  return out;
}

std::string ComparisonCsv(const ComparisonResult& result) {
  std::string out = "scenario,controller,status,verdict";
  if (!result.runs.empty()) {
    result.runs.front().metrics.VisitNumbers(
        [&](const char* name, double) { out += std::string(",") + name; });
  }
  out += "\n";
  for (const ComparisonRun& r : result.runs) {
    out += r.scenario + "," + r.controller + "," + RunStatusName(r.status) + "," + Verdict(r);
    r.metrics.VisitNumbers([&](const char*, double v) { out += "," + FormatCsvNumber(v); });
    out += "\n";
  }
  return out;
}

}  // namespace yawlab
