// `yawlab compare`: every controller on every scenario, the side-by-side table (stdout, Markdown,
// CSV), the overlaid figures per scenario and a Markdown report that embeds them.
#pragma once

#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace yawlab {

struct ComparisonRun {
  std::string scenario;
  std::string controller;
  RunStatus status;
  std::string message;
  Metrics metrics;
};

struct ComparisonResult {
  std::vector<ComparisonRun> runs;      // scenario-major, controllers in the given order
  std::vector<std::string> plot_files;  // PNGs written
  std::vector<std::string> warnings;    // plots that could not be drawn
};

// Runs every controller on every scenario; writes OUT/<scenario>/<controller>/{trace.csv,
// metrics.json}, OUT/<scenario>/*.png, OUT/comparison.{md,csv} and OUT/report.md.
ComparisonResult RunComparison(const std::vector<Scenario>& scenarios,
                               const std::vector<ControllerSpec>& controllers,
                               const std::string& out_dir, bool plots,
                               const std::string& command_line);

// The table, as plain text for a terminal (a chosen subset of the metrics).
std::string ComparisonTable(const ComparisonResult& result);
// All metrics, one row per run.
std::string ComparisonMarkdown(const ComparisonResult& result);
std::string ComparisonCsv(const ComparisonResult& result);

}  // namespace yawlab
