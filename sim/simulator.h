// The closed-loop simulation: plant (8-DOF model, RK4), driver steering, road friction, actuators,
// controller at its own sample time with zero-order hold, the scoring reference, metrics and the
// trace. One function, used by `yawlab simulate`, `compare`, `tune` and `suite`.
//
// Every step, in order: the driver's steer and the friction under each wheel are sampled; on a
// controller sample the controller sees the measurements at the step start and the actuators move
// toward its command (range and rate limits); the derivative at the step start (RK4's k1, which
// also yields the measured accelerations) is evaluated once; metrics and the trace are recorded;
// guards end the run; then the plant advances one RK4 step.
//
// Run status [decision] (docs/model.md, "Run status"): `completed`; `diverged` on any NaN/Inf in
// the state, with the time and the offending state named (nothing non-finite is ever recorded);
// `spun` when |beta| exceeds terminate_beta_deg while the total speed sqrt(vx^2 + vy^2) is at least
// 1 m/s (the model is not valid for a car going backwards); `stopped` when the total speed is below
// 1 m/s. The spin is tested first, and only above the stop speed, because beta = atan2(vy, vx) has
// no meaning at standstill; the body vx alone is no stop test (a car sliding sideways at 15 m/s has
// vx near 0). Separately the verdict `spun` of the metrics marks |beta| > spin_beta_deg (15 deg).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "control/actuators.h"
#include "control/controller.h"
#include "model/state.h"
#include "sim/metrics.h"
#include "sim/scenario.h"

namespace yawlab {

enum class RunStatus { kCompleted, kStopped, kDiverged, kSpun };
const char* RunStatusName(RunStatus status);

// One row of the trace (docs/file-formats.md, "trace.csv"). VisitColumns lists the columns once,
// for writers and tests.
struct TraceRow {
  double t_s, steer_sw_deg, delta_rw_rad, vx_mps, vy_mps, yaw_rate_radps, ax_mps2, ay_mps2,
      beta_rad, beta_dot_radps, roll_rad;
  std::array<double, kNumWheels> omega_radps, brake_Nm, slip_ratio, normal_load_N;
  double afs_rad, mz_cmd_Nm, yaw_rate_ref_radps, beta_ref_rad, beta_bound_rad, chi, rho, mu, x_m,
      y_m, psi_rad;
  ControllerDiagnostics diagnostics;

  template <class V>
  void VisitColumns(V&& v) const;
};

// A closed-loop driver (path following, speed holding: validation/), sampled every plant step and
// held over it. When a run has one, it replaces the scenario's steering profile and drive torque.
struct DriverCommand {
  double steer_sw_deg = 0.0;
  double drive_torque_Nm = 0.0;  // per driven wheel (all four, as Scenario::drive_torque_Nm)
};
class Driver {
 public:
  virtual ~Driver() = default;
  virtual void Reset(const Scenario& scenario) {}
  virtual DriverCommand Command(double t_s, const Stated& x) = 0;
};

// Takes a run's trace rows as they are recorded, instead of SimulationResult::trace
// (SimulationOptions::trace_sink): `yawlab simulate` writes trace.csv so, without holding the
// trace.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void Add(const TraceRow& row) = 0;
};

struct SimulationOptions {
  bool record_trace = true;
  TraceSink* trace_sink = nullptr;  // with record_trace: the rows go here, result.trace stays empty
  Driver* driver = nullptr;         // nullptr: the scenario's steering profile and drive torque
  ActuatorLimits actuator_limits;
  double reference_time_constant_s = 0.05;  // the scoring reference (docs/validation.md, "Metrics")
};

struct SimulationResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;  // human-readable reason when status != completed
  double end_time_s = 0;
  Stated final_state{};
  Metrics metrics;
  std::vector<TraceRow> trace;
  std::string scenario_name;
  std::string controller_name;
};

// Runs `scenario` with `controller` (nullptr: uncontrolled).
SimulationResult Simulate(const Scenario& scenario, Controller* controller,
                          const SimulationOptions& options = {});

template <class V>
void TraceRow::VisitColumns(V&& v) const {
  v("t_s", t_s);
  v("steer_sw_deg", steer_sw_deg);
  v("delta_rw_rad", delta_rw_rad);
  v("vx_mps", vx_mps);
  v("vy_mps", vy_mps);
  v("yaw_rate_radps", yaw_rate_radps);
  v("ax_mps2", ax_mps2);
  v("ay_mps2", ay_mps2);
  v("beta_rad", beta_rad);
  v("beta_dot_radps", beta_dot_radps);
  v("roll_rad", roll_rad);
  static const char* omega[] = {"omega_fl_radps", "omega_fr_radps", "omega_rl_radps",
                                "omega_rr_radps"};
  static const char* brake[] = {"brake_fl_Nm", "brake_fr_Nm", "brake_rl_Nm", "brake_rr_Nm"};
  static const char* slip[] = {"lambda_fl", "lambda_fr", "lambda_rl", "lambda_rr"};
  static const char* slip_d[] = {"lambda_d_fl", "lambda_d_fr", "lambda_d_rl", "lambda_d_rr"};
  static const char* load[] = {"fz_fl_N", "fz_fr_N", "fz_rl_N", "fz_rr_N"};
  for (int i = 0; i < kNumWheels; ++i) v(omega[i], omega_radps[i]);
  for (int i = 0; i < kNumWheels; ++i) v(brake[i], brake_Nm[i]);
  v("afs_rad", afs_rad);
  v("mz_cmd_Nm", mz_cmd_Nm);
  v("yaw_rate_ref_radps", yaw_rate_ref_radps);
  v("beta_ref_rad", beta_ref_rad);
  v("beta_bound_rad", beta_bound_rad);
  v("chi", chi);
  v("rho", rho);
  v("mu", mu);
  v("x_m", x_m);
  v("y_m", y_m);
  v("psi_rad", psi_rad);
  for (int i = 0; i < kNumWheels; ++i) v(slip[i], slip_ratio[i]);
  for (int i = 0; i < kNumWheels; ++i) v(slip_d[i], diagnostics.lambda_d[i]);
  for (int i = 0; i < kNumWheels; ++i) v(load[i], normal_load_N[i]);
  v("s1_rad", diagnostics.s1);
  v("s2_radps", diagnostics.s2);
  v("u1_N", diagnostics.u1_N);
  v("u2_Nm", diagnostics.u2_Nm);
  v("beta_est_rad", diagnostics.beta_est_rad);
  v("beta_est_error_rad",
    std::isfinite(diagnostics.beta_est_rad) ? diagnostics.beta_est_rad - beta_rad : kNotApplicable);
  v("beta_dot_est_radps", diagnostics.beta_dot_est_radps);
  v("mu_belief", diagnostics.mu_belief);
  v("yaw_rate_target_radps", diagnostics.yaw_rate_target_radps);
}

}  // namespace yawlab
