#include "validation/suite.h"

#include <fmt/format.h>

#include <algorithm>
#include <thread>

#include "model/io/atomic_file.h"
#include "validation/suite_stages.h"
#include "validation/suite_writers.h"

namespace yawlab {

SuiteResult RunSuite(const SuiteOptions& options) {
  const std::string& out = options.out_dir;
  const int jobs = options.jobs > 0
                       ? options.jobs
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const SuiteInputs inputs = LoadSuiteInputs(options);
  SuiteResult result;
  result.controllers = ControllerSlots(inputs, options);
  EnsureDirectory(out);

  // The runs, over threads and MPI ranks.
  RunFirstStage(inputs, options, jobs, &result);
  RunSineWithDwellStage(inputs.base, options, jobs, &result);
  for (const ComparisonRun& r : result.paper.runs) {
    if (r.status == RunStatus::kDiverged) result.any_diverged = true;
  }
  if (!Ranks::root()) return result;

  // The files, plots and report (the root rank only), in a fixed order.
  const LaneChangeLayout layout = MakeLaneChangeLayout(inputs.base, options.lane_change);
  const SuitePlots plots = MakeSuitePlots(result, options, layout);
  WriteFmvss126Csv(result, out + "/fmvss126", &result.files);
  WriteIso3888Csv(result, options, layout, out + "/iso3888", &result.files);
  WriteIso7401Csv(result, out + "/iso7401", &result.files);
  if (options.plots) DrawPlots(plots.jobs, jobs, &result);
  for (const std::string& w : result.paper.warnings) result.warnings.push_back(w);
  const std::string md = SuiteMarkdown(result, options, inputs, layout, plots);
  WriteFileAtomic(out + "/suite_summary.json", SuiteSummaryJson(result, options));
  result.files.push_back(out + "/suite_summary.json");
  WriteFileAtomic(out + "/report.md", md);
  result.files.push_back(out + "/report.md");
  // The kept traces are in their files now.
  for (SuiteControllerResult& c : result.controllers) {
    for (SwdRun& r : c.fmvss126.runs) r.trace.clear();
    for (SpeedSearch& s : c.lane_change) {
      s.best.trace.clear();
      s.first_fail.trace.clear();
    }
    c.iso7401.trace.clear();
    c.iso4138[1].trace.clear();
  }
  return result;
}

std::string SuiteSummary(const SuiteResult& result, const SuiteOptions& options) {
  std::string s;
  for (const SuiteControllerResult& c : result.controllers) {
    s += fmt::format(
        "FMVSS 126   {:<16} A = {:5.1f} deg  {:2d} runs: {:2d} PASS, {:2d} FAIL, {}{}\n", c.label,
        c.fmvss126.a_deg, static_cast<int>(c.fmvss126.runs.size()), c.fmvss126.passed(),
        c.fmvss126.failed(), c.fmvss126.compliant() ? "COMPLIANT" : "NOT COMPLIANT",
        c.fmvss126.error.empty() ? "" : "  (" + c.fmvss126.error + ")");
  }
  const size_t n_mu = options.lane_change_mu.size();
  ForEachLaneChangeSearch(
      result, n_mu, [&](const SuiteControllerResult& c, const SpeedSearch& r, size_t part) {
        s += fmt::format("{:<11} {:<16} mu = {:.2f}  highest entry speed passed {} km/h\n",
                         PartShort(r.part), c.label, r.mu, SpeedText(r, options.lane_change));
      });
  for (const SuiteControllerResult& c : result.controllers) {
    s += fmt::format(
        "ISO 4138    {:<16} understeer gradient {:+.3f} deg/g (right), {:+.3f} deg/g (left)\n",
        c.label, c.iso4138[1].understeer_gradient_deg_per_g,
        c.iso4138[0].understeer_gradient_deg_per_g);
    s += fmt::format(
        "ISO 7401    {:<16} yaw-rate response time {:.3f} s, overshoot {:.1f} %, gain {:.4f} 1/s\n",
        c.label, c.iso7401.yaw_rate.response_time_s, 100.0 * c.iso7401.yaw_rate.overshoot,
        c.iso7401.yaw_rate.gain);
  }
  return s;
}

}  // namespace yawlab
