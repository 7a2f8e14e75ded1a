#include "sim/metrics.h"

#include <algorithm>

namespace yawlab {

MetricsAccumulator::MetricsAccumulator(double score_from_s, double spin_beta_rad,
                                       double initial_speed_mps)
    : score_from_s_(score_from_s),
      spin_beta_rad_(spin_beta_rad),
      initial_speed_mps_(initial_speed_mps) {}

void MetricsAccumulator::AddPlantStep(const MetricsSample& s) {
  const double abs_beta = std::abs(s.beta_rad);
  m_.peak_abs_beta_rad = std::max(m_.peak_abs_beta_rad, abs_beta);
  m_.beta_bound_violation_rad_s += std::max(0.0, abs_beta - s.beta_bound_rad) * s.dt_s;
  m_.peak_abs_ay_mps2 = std::max(m_.peak_abs_ay_mps2, std::abs(s.ay_mps2));
  m_.peak_abs_yaw_rate_radps = std::max(m_.peak_abs_yaw_rate_radps, std::abs(s.yaw_rate_radps));
  m_.peak_abs_roll_rad = std::max(m_.peak_abs_roll_rad, std::abs(s.roll_rad));
  if (!m_.spun && abs_beta > spin_beta_rad_) {
    m_.spun = true;
    m_.spin_time_s = s.t_s;
  }
  if (s.t_s >= score_from_s_) {
    const double e = s.yaw_rate_radps - s.yaw_rate_ref_radps;
    sq_error_integral_ += e * e * s.dt_s;
    scored_time_s_ += s.dt_s;
    m_.max_abs_yaw_rate_error_radps = std::max(m_.max_abs_yaw_rate_error_radps, std::abs(e));
  }
  double brake_sum = 0;
  for (double b : s.applied->brake_torque_Nm) brake_sum += b;
  m_.brake_effort_Nms += brake_sum * s.dt_s;
  m_.afs_effort_rad_s += std::abs(s.applied->afs_rad) * s.dt_s;
  for (int i = 0; i < kNumWheels; ++i) {
    lock_time_s_[i] = s.slip_ratio[i] <= -0.95 ? lock_time_s_[i] + s.dt_s : 0.0;
    m_.longest_wheel_lock_s = std::max(m_.longest_wheel_lock_s, lock_time_s_[i]);
  }
}

void MetricsAccumulator::AddControllerSample(const ActuatorCommand& command,
                                             const ControllerDiagnostics& d, double dt_s,
                                             const std::array<double, kNumWheels>& slip_ratio) {
  if (have_previous_command_) {
    m_.afs_chattering_radps += std::abs(command.afs_rad - previous_command_.afs_rad);
    for (int i = 0; i < kNumWheels; ++i) {
      m_.brake_chattering_Nmps +=
          std::abs(command.brake_torque_Nm[i] - previous_command_.brake_torque_Nm[i]);
    }
  }
  previous_command_ = command;
  have_previous_command_ = true;
  if (std::isfinite(d.mz_cmd_Nm)) {
    if (have_previous_mz_) m_.mz_chattering_Nmps += std::abs(d.mz_cmd_Nm - previous_mz_);
    previous_mz_ = d.mz_cmd_Nm;
    have_previous_mz_ = true;
  }
  if (std::isfinite(d.rho)) {
    have_rho_ = true;
    time_rho_[d.rho <= 0.0 ? 0 : (d.rho >= 1.0 ? 2 : 1)] += dt_s;
  }
  bool braked = false, held = true;
  for (int i = 0; i < kNumWheels; ++i) {
    if (!std::isfinite(d.lambda_d[i])) continue;
    braked = true;
    held = held && std::abs(slip_ratio[i] - d.lambda_d[i]) <= 0.01;
  }
  if (braked) {
    braked_time_s_ += dt_s;
    if (held) slip_held_time_s_ += dt_s;
  }
}

Metrics MetricsAccumulator::Finish(double final_vx_mps, double duration_s) const {
  Metrics m = m_;
  m.yaw_rate_rms_error_radps =
      scored_time_s_ > 0 ? std::sqrt(sq_error_integral_ / scored_time_s_) : 0.0;
  m.speed_loss_mps = initial_speed_mps_ - final_vx_mps;
  m.duration_s = duration_s;
  if (duration_s > 0) {
    m.afs_chattering_radps /= duration_s;
    m.brake_chattering_Nmps /= duration_s;
    m.mz_chattering_Nmps /= duration_s;
  }
  if (have_rho_) {
    m.time_rho_zero_s = time_rho_[0];
    m.time_rho_between_s = time_rho_[1];
    m.time_rho_one_s = time_rho_[2];
  }
  if (braked_time_s_ > 0) m.slip_hold_share = slip_held_time_s_ / braked_time_s_;
  return m;
}

}  // namespace yawlab
