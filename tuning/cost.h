// The tuning cost (docs/tuning.md, "The cost"): a weighted sum of normalised terms over a scenario
// set and an uncertainty set (every scenario on every corner), plus the figures the constraints
// need.
//
//   term                  metric (sim/metrics.h)                 scale (what counts as "1")
//   yaw_rate_rms          yaw_rate_rms_error_radps                   0.02 rad/s
//   sideslip_violation    beta_bound_violation_rad_s, capped at      0.01 rad*s
//                         0.2 rad*s per run: a spun run counts 20 and no more, so a scenario
//                         every controller spins in (jturn_ice_entry) cannot drown the rest
//   brake_effort          brake_effort_Nms                           2000 N*m*s
//   afs_effort            afs_effort_rad_s                           0.2 rad*s
//   chattering            afs_chattering_radps / 1 rad/s + brake_chattering_Nmps / 1e5 N*m/s
//   speed_loss            speed_loss_mps                             5 m/s
// Each term is the mean over the runs of metric/scale; the cost is sum(weight * term). The runs
// of one evaluation are independent and run on `jobs` threads (and over MPI ranks:
// tuning/parallel_map.h); their results are summed in a fixed order, so the cost is bit-identical
// whatever the thread and rank count.
#pragma once

#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "tuning/uncertainty.h"

namespace yawlab {

struct CostWeights {
  double yaw_rate_rms = 1.0;
  double sideslip_violation = 1.0;
  double brake_effort = 0.05;
  double afs_effort = 0.05;
  double chattering = 0.05;
  double speed_loss = 0.05;
};

struct CostTerms {
  double yaw_rate_rms = 0, sideslip_violation = 0, brake_effort = 0, afs_effort = 0, chattering = 0,
         speed_loss = 0;
  double total = 0;
  // For the constraints and the report.
  double max_peak_beta_rad = 0;
  double max_wheel_lock_s = 0;
  int spun_runs = 0;
  int diverged_runs = 0;
  int runs = 0;
  std::vector<double> peak_beta_rad;             // per run, in the order scenario x corner
  std::vector<double> yaw_rate_rms_error_radps;  // per run, in the same order

  template <class V>
  void VisitTerms(V&& v) const {
    v("yaw_rate_rms", yaw_rate_rms);
    v("sideslip_violation", sideslip_violation);
    v("brake_effort", brake_effort);
    v("afs_effort", afs_effort);
    v("chattering", chattering);
    v("speed_loss", speed_loss);
  }
};

class CostFunction {
 public:
  CostFunction(std::vector<Scenario> scenarios, UncertaintySet uncertainty, CostWeights weights,
               int jobs);
  // Runs every scenario on every corner with a fresh controller from `spec`.
  CostTerms Evaluate(const ControllerSpec& spec) const;
  int runs_per_evaluation() const { return static_cast<int>(cases_.size()); }
  // The same evaluation in two parts, for callers that schedule the runs themselves: run case i
  // (scenario-major, corners inner), then sum every case's result in order.
  struct CaseResult {
    Metrics metrics;
    RunStatus status = RunStatus::kCompleted;
  };
  CaseResult RunCase(const ControllerSpec& spec, size_t i) const;
  CostTerms Sum(const std::vector<CaseResult>& results) const;
  const std::vector<Scenario>& scenarios() const { return scenarios_; }
  const UncertaintySet& uncertainty() const { return uncertainty_; }
  const CostWeights& weights() const { return weights_; }
  int jobs() const { return jobs_; }

 private:
  std::vector<Scenario> scenarios_;
  UncertaintySet uncertainty_;
  CostWeights weights_;
  int jobs_;
  std::vector<Scenario> cases_;  // scenario x corner
};

}  // namespace yawlab
