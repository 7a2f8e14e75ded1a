#include "validation/comparison.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "model/io/atomic_file.h"
#include "model/io/csv.h"
#include "model/io/table.h"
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
  Table table({{"scenario", Align::kLeft, sw, 0},
               {"controller", Align::kLeft, cw},
               {"status", Align::kLeft, 9},
               {"verdict", Align::kLeft, 8},
               {"peak|b|", Align::kRight, 9},
               {"r RMS err", Align::kRight, 10},
               {"peak ay", Align::kRight, 8},
               {"brake N*m*s", Align::kRight, 10},
               {"AFS r*s", Align::kRight, 8},
               {"dv m/s", Align::kRight, 7}});
  table.Row({"", "", "", "", "rad", "rad/s", "m/s^2", "", "", ""});
  for (const ComparisonRun& r : result.runs) {
    const Metrics& m = r.metrics;
    table.Row({r.scenario, r.controller, RunStatusName(r.status), Verdict(r),
               FixedOrDash(m.peak_abs_beta_rad, 4), FixedOrDash(m.yaw_rate_rms_error_radps, 4),
               FixedOrDash(m.peak_abs_ay_mps2, 2), FixedOrDash(m.brake_effort_Nms, 0),
               FixedOrDash(m.afs_effort_rad_s, 4), FixedOrDash(m.speed_loss_mps, 2)});
  }
  return table.Text();
}

namespace {

// The runs with every metric: the cells of comparison.md (a non-finite metric as "-") and of
// comparison.csv (every metric as FormatCsvNumber writes it).
Table AllMetrics(const ComparisonResult& result, bool markdown) {
  std::vector<TableColumn> columns = {{"scenario"}, {"controller"}, {"status"}, {"verdict"}};
  if (!result.runs.empty()) {
    result.runs.front().metrics.VisitNumbers([&](const char* name, double) {
      columns.push_back({name, Align::kRight});
    });
  }
  Table table(columns);
  for (const ComparisonRun& r : result.runs) {
    std::vector<std::string> cells = {r.scenario, r.controller, RunStatusName(r.status),
                                      Verdict(r)};
    r.metrics.VisitNumbers([&](const char*, double v) {
      cells.push_back(markdown && !std::isfinite(v) ? std::string("-") : FormatCsvNumber(v));
    });
    table.Row(cells);
  }
  return table;
}

}  // namespace

std::string ComparisonMarkdown(const ComparisonResult& result) {
  return AllMetrics(result, true).Markdown();
}

std::string ComparisonCsv(const ComparisonResult& result) {
  return AllMetrics(result, false).Csv();
}

}  // namespace yawlab
