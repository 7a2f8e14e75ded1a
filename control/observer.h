// Sideslip observer: the structure of Piyabongkarn et al. (IEEE TCST 2009) that the paper uses
// (docs/controller.md, "Observer"). Two estimates of beta, blended by a complementary filter:
//   kinematic   beta_dot_kin = ay/vx - r                 (exact in transients, drifts with bias)
//   model-based beta_model   = b*r/vx - alpha_r(Fyr)     (no drift, wrong near saturation)
// where the rear axle force comes from the measured motion,
//   Fyr = (a*m*ay - Izz*r_dot + Mz_brake) / l,
// and alpha_r inverts the nominal Dugoff tires of the rear axle at their estimated loads (static,
// longitudinal and lateral transfer from the measured ax, ay) and measured slip ratios. (The
// upper layer's parabola of eq. 28 is too crude here: near the limit it puts alpha_r at half of
// the Dugoff plant's, and the estimate with it was 60 % short on jturn_slippery.) The blend
//   beta_hat_dot = beta_dot_kin + (beta_model - beta_hat) / tau_blend
// trusts the kinematic path at frequencies above 1/tau_blend and the model below. Near the
// friction limit the tire inverse loses its information (the force no longer depends on the slip
// angle), so the model's weight falls with the rear axle's force utilisation: the correction is
// scaled by (1 - u^2) with u = |Fyr|/(mu*Fzr), clamped to [0, 1].
#pragma once

#include "control/controller.h"
#include "model/first_order_filter.h"
#include "model/vehicle_params.h"

namespace yawlab {

struct ObserverConfig {
  double blend_time_constant_s = 0.3;       // complementary-filter crossover 1/tau
  double yaw_accel_time_constant_s = 0.02;  // filtered derivative of the measured yaw rate
  double min_speed_mps = 3.0;               // below this the estimate is held at zero
  bool saturation_weighting = true;         // the (1 - u^2) model weight described above
};

struct ObserverOutput {
  double beta_rad = 0;
  double beta_dot_radps = 0;    // the blended estimate's derivative
  double beta_model_rad = 0;    // the model-based estimate alone
  double yaw_accel_radps2 = 0;  // filtered derivative of the measured yaw rate
  double fy_front_N = 0;        // axle forces from the measured motion
  double fy_rear_N = 0;
  double model_weight = 0;  // the saturation weighting applied to the correction
};

class SideslipObserver {
 public:
  SideslipObserver(const VehicleParamsd& nominal, const ObserverConfig& config);
  void Reset();
  // One sample. `mz_brake_Nm` is the yaw moment of the brakes as applied over the last sample
  // (YawMomentOfBrakes), `mu` the friction belief.
  ObserverOutput Update(const Measurement& m, double mz_brake_Nm, double mu, double dt_s);
  const ObserverConfig& config() const { return config_; }

 private:
  VehicleParamsd p_;
  ObserverConfig config_;
  bool started_ = false;
  double beta_ = 0.0;
  double last_r_ = 0.0;
  double yaw_accel_ = 0.0;
  double last_tan_alpha_rear_ = 0.0;  // warm start of the tire inverse
  FirstOrderBlend yaw_accel_blend_;
};

// Yaw moment (N*m, > 0 toward a right turn) that brake torques produce through eq. 27 when the
// wheel dynamics are quasi-static (F_x = -T_b / R_w on each wheel).
double YawMomentOfBrakes(const VehicleParamsd& p, const ActuatorCommand& applied);

}  // namespace yawlab
