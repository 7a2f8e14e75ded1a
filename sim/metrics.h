// The metrics of every run (docs/validation.md, "Metrics"), accumulated online at the full plant
// rate so that the trace's row spacing never changes a figure.
#pragma once

#include <array>
#include <cmath>

#include "control/controller.h"

namespace yawlab {

struct Metrics {
  double yaw_rate_rms_error_radps = 0;  // vs the saturated, filtered reference, t >= score_from_s
  double max_abs_yaw_rate_error_radps = 0;  // same window
  double peak_abs_beta_rad = 0;
  double beta_bound_violation_rad_s = 0;  // integral of max(0, |beta| - beta_bound)
  double peak_abs_ay_mps2 = 0;
  double peak_abs_yaw_rate_radps = 0;
  double peak_abs_roll_rad = 0;
  double brake_effort_Nms = 0;       // integral of the sum of the four applied brake torques
  double afs_effort_rad_s = 0;       // integral of |applied AFS correction|
  double afs_chattering_radps = 0;   // total variation of the AFS command per second
  double brake_chattering_Nmps = 0;  // total variation of the brake commands (summed) per second
  double mz_chattering_Nmps = 0;     // total variation of the yaw-moment command per second
  double speed_loss_mps = 0;         // initial minus final vx
  double time_rho_zero_s = kNotApplicable;  // time with rho = 0 (AFS only); NaN without rho
  double time_rho_between_s = kNotApplicable;
  double time_rho_one_s = kNotApplicable;
  double slip_hold_share = kNotApplicable;  // share of braked time with |lambda - lambda_d| <= 0.01
  double longest_wheel_lock_s = 0;          // longest time any wheel spent at lambda <= -0.95
  double duration_s = 0;                    // simulated time
  bool spun = false;                        // |beta| exceeded spin_beta_deg at some point
  double spin_time_s = kNotApplicable;      // first time |beta| exceeded spin_beta_deg

  // Every numeric metric by its file name (units in the name), for writers and tables.
  template <class V>
  void VisitNumbers(V&& v) const {
    v("yaw_rate_rms_error_radps", yaw_rate_rms_error_radps);
    v("max_abs_yaw_rate_error_radps", max_abs_yaw_rate_error_radps);
    v("peak_abs_beta_rad", peak_abs_beta_rad);
    v("beta_bound_violation_rad_s", beta_bound_violation_rad_s);
    v("peak_abs_ay_mps2", peak_abs_ay_mps2);
    v("peak_abs_yaw_rate_radps", peak_abs_yaw_rate_radps);
    v("peak_abs_roll_rad", peak_abs_roll_rad);
    v("brake_effort_Nms", brake_effort_Nms);
    v("afs_effort_rad_s", afs_effort_rad_s);
    v("afs_chattering_radps", afs_chattering_radps);
    v("brake_chattering_Nmps", brake_chattering_Nmps);
    v("mz_chattering_Nmps", mz_chattering_Nmps);
    v("speed_loss_mps", speed_loss_mps);
    v("time_rho_zero_s", time_rho_zero_s);
    v("time_rho_between_s", time_rho_between_s);
    v("time_rho_one_s", time_rho_one_s);
    v("slip_hold_share", slip_hold_share);
    v("longest_wheel_lock_s", longest_wheel_lock_s);
    v("duration_s", duration_s);
    v("spin_time_s", spin_time_s);
  }
};

// One plant step's worth of what the metrics need.
struct MetricsSample {
  double t_s;
  double dt_s;
  double beta_rad;
  double beta_bound_rad;
  double yaw_rate_radps;
  double yaw_rate_ref_radps;
  double ay_mps2;
  double roll_rad;
  double vx_mps;
  const ActuatorCommand* applied;
  std::array<double, kNumWheels> slip_ratio;
};

class MetricsAccumulator {
 public:
  MetricsAccumulator(double score_from_s, double spin_beta_rad, double initial_speed_mps);
  void AddPlantStep(const MetricsSample& s);
  // Once per controller sample, with the command it asked for and its diagnostics.
  void AddControllerSample(const ActuatorCommand& command, const ControllerDiagnostics& d,
                           double dt_s, const std::array<double, kNumWheels>& slip_ratio);
  Metrics Finish(double final_vx_mps, double duration_s) const;

 private:
  double score_from_s_, spin_beta_rad_, initial_speed_mps_;
  Metrics m_;
  double sq_error_integral_ = 0, scored_time_s_ = 0;
  bool have_previous_command_ = false;
  ActuatorCommand previous_command_;
  double previous_mz_ = 0;
  bool have_previous_mz_ = false;
  bool have_rho_ = false;
  double time_rho_[3] = {0, 0, 0};
  double braked_time_s_ = 0, slip_held_time_s_ = 0;
  std::array<double, kNumWheels> lock_time_s_{};
};

}  // namespace yawlab
