#include "model/reference_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace yawlab {
namespace {
double SignedMin(double value, double limit) {
  return std::copysign(std::min(std::abs(value), limit), value);
}
}  // namespace

ReferenceModel::ReferenceModel(const VehicleParamsd& nominal, double time_constant_s,
                               bool include_roll_steer, bool bicycle_dynamics)
    : nominal_(nominal),
      time_constant_s_(time_constant_s),
      k_phi_(0.0),
      bicycle_(bicycle_dynamics) {
  if (!(time_constant_s > 0.0)) {
    throw std::invalid_argument("reference_time_constant_s must be > 0");
  }
  const VehicleParamsd& p = nominal_;
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m, l = a + b;
  const double m = p.mass_kg;
  const double cf = p.front_cornering_stiffness_N_per_rad;  // per tire
  const double cr = p.rear_cornering_stiffness_N_per_rad;
  k_us_ = m * (b * cr - a * cf) / (2.0 * l * cf * cr);
  beta_k_ = a / l * m / (2.0 * cr);
  if (include_roll_steer) {
    const double ms_hc = p.sprung_mass_kg * p.roll_arm_m;
    const double k_phi = ms_hc / (p.roll_stiffness_Nm_per_rad - ms_hc * p.gravity_mps2);
    k_phi_ = k_phi;
    k_us_ += (p.front_roll_steer_rad_per_rad - p.rear_roll_steer_rad_per_rad) * k_phi;
    beta_k_ += p.rear_roll_steer_rad_per_rad * k_phi;
  }
}

ReferenceOutput ReferenceModel::Targets(double delta_rw_rad, double vx_mps, double mu) const {
  const VehicleParamsd& p = nominal_;
  const double b = p.cg_to_rear_axle_m, l = p.wheelbase_m();
  const double vx = std::max(std::abs(vx_mps), p.min_speed_mps);
  const double denom = std::max(l + k_us_ * vx * vx, 0.5 * l);
  ReferenceOutput out;
  out.yaw_rate_ss_radps = vx / denom * delta_rw_rad;
  out.beta_ss_rad = (b - beta_k_ * vx * vx) / denom * delta_rw_rad;
  const double g = p.gravity_mps2;
  if (mu != cached_mu_) {  // atan only when the friction belief changes
    cached_mu_ = mu;
    cached_beta_bound_rad_ = std::atan(0.02 * mu * g);
  }
  out.beta_bound_rad = cached_beta_bound_rad_;
  out.yaw_rate_target_radps = SignedMin(out.yaw_rate_ss_radps, 0.85 * mu * g / vx);
  out.beta_target_rad = SignedMin(out.beta_ss_rad, out.beta_bound_rad);
  return out;
}

ReferenceOutput ReferenceModel::Step(double delta_rw_rad, double vx_mps, double mu, double dt_s) {
  ReferenceOutput out = Targets(delta_rw_rad, vx_mps, mu);
  if (bicycle_) {
    const VehicleParamsd& p = nominal_;
    const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
    const double cf = 2.0 * p.front_cornering_stiffness_N_per_rad;  // an axle
    const double cr = 2.0 * p.rear_cornering_stiffness_N_per_rad;
    const double vx = std::max(std::abs(vx_mps), p.min_speed_mps);
    const double phi = -k_phi_ * model_ay_;
    const double alpha_f = delta_rw_rad + p.front_roll_steer_rad_per_rad * phi - beta_state_ -
                           a * yaw_rate_state_ / vx;
    const double alpha_r =
        p.rear_roll_steer_rad_per_rad * phi - beta_state_ + b * yaw_rate_state_ / vx;
    // The axle forces lag their slip angles as the tires do (eq. 19, tau = RL/vx).
    const double lag = 1.0 - std::exp(-dt_s * vx / p.relaxation_length_m);
    const double fy_f = front_force_N_, fy_r = rear_force_N_;
    front_force_N_ += lag * (cf * alpha_f - front_force_N_);
    rear_force_N_ += lag * (cr * alpha_r - rear_force_N_);
    double r_dot = (a * fy_f - b * fy_r) / p.yaw_inertia_kgm2;
    double beta_dot = (fy_f + fy_r) / (p.mass_kg * vx) - yaw_rate_state_;
    const double r_max = 0.85 * mu * p.gravity_mps2 / vx;
    // Held at the adhesion limit (eq. 23): no derivative pushing beyond it.
    if (std::abs(yaw_rate_state_) >= r_max && r_dot * yaw_rate_state_ > 0.0) r_dot = 0.0;
    out.yaw_rate_radps = yaw_rate_state_;
    out.yaw_rate_dot_radps2 = r_dot;
    out.beta_rad = SignedMin(beta_state_, out.beta_bound_rad);
    out.beta_dot_radps = std::abs(beta_state_) < out.beta_bound_rad ? beta_dot : 0.0;
    model_ay_ = vx * (beta_dot + yaw_rate_state_);
    yaw_rate_state_ = SignedMin(yaw_rate_state_ + dt_s * r_dot, r_max);
    beta_state_ += dt_s * beta_dot;
    // An oversteering model beyond its critical speed diverges in beta; the adhesion limits bound
    // what a car can do, so the state is kept within twice the bound.
    beta_state_ = SignedMin(beta_state_, 2.0 * out.beta_bound_rad);
    return out;
  }
  out.yaw_rate_radps = yaw_rate_state_;
  out.beta_rad = beta_state_;
  out.yaw_rate_dot_radps2 = (out.yaw_rate_target_radps - yaw_rate_state_) / time_constant_s_;
  out.beta_dot_radps = (out.beta_target_rad - beta_state_) / time_constant_s_;
  const double blend = blend_(dt_s, time_constant_s_);
  yaw_rate_state_ += blend * (out.yaw_rate_target_radps - yaw_rate_state_);
  beta_state_ += blend * (out.beta_target_rad - beta_state_);
  return out;
}

void ReferenceModel::Reset(double yaw_rate_radps, double beta_rad) {
  yaw_rate_state_ = yaw_rate_radps;
  beta_state_ = beta_rad;
  model_ay_ = 0.0;
  front_force_N_ = rear_force_N_ = 0.0;
}

}  // namespace yawlab
