// The 2-DOF reference model of the paper (section 2.3, eqs. 20-24): desired yaw rate and sideslip.
//
//   r_ss    = vx / (l + K_US*vx^2) * delta_f                                  (20)
//   beta_ss = (b - a*m*vx^2/(2*l*C_alpha_r)) / (l + K_US*vx^2) * delta_f      (21)
//   K_US    = m*(b*C_alpha_r - a*C_alpha_f) / (2*l*C_alpha_f*C_alpha_r)      (22)
// with per-tire stiffness C_alpha (hence the factors 2), saturated at the adhesion limits
//   r_d     = sign(r_ss) * min(|r_ss|, 0.85*mu*g/vx)                          (23)
//   beta_d  = sign(beta_ss) * min(|beta_ss|, atan(0.02*mu*g))                 (24)
// [decision] With include_roll_steer (a controller option; the scoring reference never uses it)
// K_US also holds the nominal vehicle's roll steer, so that the target is the car's own linear
// response:
//   K_US += (K_rsf - K_rsr) * k_phi,   beta_ss's a*m/(2*l*C_alpha) term += K_rsr * k_phi,
//   k_phi = m_s*h_c / (K_theta - m_s*g*h_c)      (steady roll phi = -k_phi*ay, eqs. 4, 10, 11)
// and the denominator l + K_US*vx^2 is kept >= l/2 (an oversteering car has a critical speed, where
// the linear model's yaw gain is infinite; the target keeps the gain of twice a neutral car's).
// [decision] With bicycle_dynamics (a controller option; the scoring reference never uses it) the
// targets are not first-order lags of the steady state but the states of the linear bicycle model
// itself (the nominal axle stiffnesses 2*C_alpha, axle forces lagging their slip angles as the
// tires do (eq. 19), roll steer as above with the roll angle of the model's own last ay), driven by
// the road-wheel angle:
//   m*vx*(beta_dot + r) = Cf*alpha_f + Cr*alpha_r,   Izz*r_dot = a*Cf*alpha_f - b*Cr*alpha_r
// saturated as eqs. 23-24 (the yaw-rate state is held at 0.85*mu*g/vx, the sideslip output at the
// bound). In the linear range the car then matches its reference through a transient too, so a
// controller tracking it acts on what the limit changes, not on the car's own yaw lag.
// [decision] (docs/model.md, "The reference model") both targets pass a first-order filter (time
// constant reference_time_constant_s, default 0.05 s), so the derivatives that eq. 32 needs exist
// and are computed analytically ((target - filtered) / tau), never by differencing. mu is the
// friction belief of whoever runs the model (the scenario's true mu for scoring, as in the paper).
#pragma once

#include "model/first_order_filter.h"
#include "model/vehicle_params.h"

namespace yawlab {

struct ReferenceOutput {
  double yaw_rate_ss_radps = 0;      // eq. 20, unsaturated
  double beta_ss_rad = 0;            // eq. 21, unsaturated
  double yaw_rate_target_radps = 0;  // eq. 23 applied (before the filter)
  double beta_target_rad = 0;        // eq. 24 applied (before the filter)
  double yaw_rate_radps = 0;         // r_d: filtered, what controllers track
  double beta_rad = 0;               // beta_d: filtered
  double yaw_rate_dot_radps2 = 0;    // analytic derivative of r_d
  double beta_dot_radps = 0;         // analytic derivative of beta_d
  double beta_bound_rad = 0;         // atan(0.02*mu*g): the sideslip bound itself
};

class ReferenceModel {
 public:
  ReferenceModel(const VehicleParamsd& nominal, double time_constant_s,
                 bool include_roll_steer = false, bool bicycle_dynamics = false);

  // Steady-state targets and the bound at road-wheel angle delta_rw_rad, speed vx_mps, friction mu.
  ReferenceOutput Targets(double delta_rw_rad, double vx_mps, double mu) const;

  // Advances the filters over one sample of length dt_s (exact for a target held over the sample)
  // and returns the filtered reference at the start of the sample with its derivatives.
  ReferenceOutput Step(double delta_rw_rad, double vx_mps, double mu, double dt_s);

  void Reset(double yaw_rate_radps = 0.0, double beta_rad = 0.0);
  double time_constant_s() const { return time_constant_s_; }

 private:
  VehicleParamsd nominal_;
  double time_constant_s_;
  double k_us_;    // understeer gradient, rad per m/s^2
  double beta_k_;  // the v^2 coefficient of beta_ss's numerator
  double k_phi_;   // steady roll per lateral acceleration (0 without roll steer)
  bool bicycle_;
  double model_ay_ = 0.0;  // the bicycle model's last lateral acceleration
  double front_force_N_ = 0.0, rear_force_N_ = 0.0;  // its lagged axle forces
  double yaw_rate_state_ = 0.0;
  double beta_state_ = 0.0;
  FirstOrderBlend blend_;
  mutable double cached_mu_ = -1.0;
  mutable double cached_beta_bound_rad_ = 0.0;
};

}  // namespace yawlab
