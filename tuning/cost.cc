#include "tuning/cost.h"

#include <algorithm>

#include "tuning/parallel_map.h"

namespace yawlab {

CostFunction::CostFunction(std::vector<Scenario> scenarios, UncertaintySet uncertainty,
                           CostWeights weights, int jobs)
    : scenarios_(std::move(scenarios)),
      uncertainty_(std::move(uncertainty)),
      weights_(weights),
      jobs_(std::max(1, jobs)) {
  for (const Scenario& s : scenarios_) {
    if (uncertainty_.corners.empty()) {
      cases_.push_back(s);
    } else {
      for (const UncertaintyCorner& c : uncertainty_.corners) cases_.push_back(ApplyCorner(s, c));
    }
  }
}

CostFunction::CaseResult CostFunction::RunCase(const ControllerSpec& spec, size_t i) const {
  SimulationOptions options;
  options.record_trace = false;
  options.actuator_limits = spec.limits;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  const SimulationResult r = Simulate(cases_.at(i), controller.get(), options);
  return {r.metrics, r.status};
}

CostTerms CostFunction::Evaluate(const ControllerSpec& spec) const {
  // Over threads and MPI ranks (tuning/parallel_map.h); CaseResult travels as bytes.
  std::vector<CaseResult> results(cases_.size());
  ParallelMap(jobs_, &results, [&](size_t i) { return RunCase(spec, i); });
  return Sum(results);
}

CostTerms CostFunction::Sum(const std::vector<CaseResult>& results) const {
  const size_t n = results.size();
  CostTerms c;
  c.runs = static_cast<int>(n);
  for (size_t i = 0; i < n; ++i) {  // fixed order: the sum does not depend on the threads
    const Metrics& m = results[i].metrics;
    c.yaw_rate_rms += m.yaw_rate_rms_error_radps / 0.02;
    c.sideslip_violation += std::min(m.beta_bound_violation_rad_s, 0.2) / 0.01;
    c.brake_effort += m.brake_effort_Nms / 2000.0;
    c.afs_effort += m.afs_effort_rad_s / 0.2;
    c.chattering += m.afs_chattering_radps / 1.0 + m.brake_chattering_Nmps / 1e5;
    c.speed_loss += m.speed_loss_mps / 5.0;
    c.max_peak_beta_rad = std::max(c.max_peak_beta_rad, m.peak_abs_beta_rad);
    c.peak_beta_rad.push_back(m.peak_abs_beta_rad);
    c.yaw_rate_rms_error_radps.push_back(m.yaw_rate_rms_error_radps);
    c.max_wheel_lock_s = std::max(c.max_wheel_lock_s, m.longest_wheel_lock_s);
    if (m.spun) ++c.spun_runs;
    if (results[i].status == RunStatus::kDiverged) ++c.diverged_runs;
  }
  const double inv = n > 0 ? 1.0 / static_cast<double>(n) : 0.0;
  c.yaw_rate_rms *= inv;
  c.sideslip_violation *= inv;
  c.brake_effort *= inv;
  c.afs_effort *= inv;
  c.chattering *= inv;
  c.speed_loss *= inv;
  const CostWeights& w = weights_;
  c.total = w.yaw_rate_rms * c.yaw_rate_rms + w.sideslip_violation * c.sideslip_violation +
            w.brake_effort * c.brake_effort + w.afs_effort * c.afs_effort +
            w.chattering * c.chattering + w.speed_loss * c.speed_loss;
  return c;
}

}  // namespace yawlab
