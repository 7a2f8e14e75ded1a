// Lower layer: the corrective yaw moment becomes brake torques through a wheel-slip sliding-mode
// controller (paper eqs. 52-62; docs/controller.md, "Lower layer").
//
// Wheel selection: M_z > 0 (toward a right turn) brakes the right side, M_z < 0 the left side;
// desired force F_x,d = -2*|M_z|/T (eq. 52), shared between that side's wheels. The paper brakes
// the rear wheel only (both shares 0). [decision] Four-wheel braking: a moment against the yaw rate
// (M_z*r <= 0: an oversteer correction, on the outer side) puts front_share_oversteer of it on the
// front wheel, a moment with the yaw rate (understeer, inner side) front_share_understeer; a
// braked front wheel loses lateral force too, which is benign there (the car understeers), so it
// has its own slip cap max_front_brake_slip.
// Desired slip: the nominal Dugoff model inverted at the wheel's estimated slip angle, load and
// friction belief (nominal_model.h), capped at max_brake_slip [decision]: Dugoff's F_x keeps
// growing with |lambda| while the lateral force collapses, so without a cap the braked rear wheel
// locks and the car spins faster than without control.
// Slip SMC [decision on signs]: with I_w*omega_dot = T_drive - T_brake - R_w*F_t and braking slip
// lambda = R_w*omega/v - 1, lambda_dot = R_w/(I_w*v)*(T_drive - T_brake - R_w*F_t)
// - (1 + lambda)*v_dot/v; setting lambda_dot = lambda_d_dot - K3*tanh(S3/phi3), S3 = lambda -
// lambda_d, gives
//   T_brake = T_drive - R_w*F_t_hat - (I_w*v/R_w)*(lambda_d_dot - K3*tanh(S3/phi3) +
//   (1+lambda)*ax/v)
// (eq. 61 up to the sign convention), clamped to >= 0; F_t_hat from the nominal Dugoff model at
// the measured slip, v_dot approximated by the measured ax. lambda_d passes a first-order filter so
// that lambda_d_dot is analytic. A wheel that is not commanded gets zero torque.
#pragma once

#include <array>

#include "control/controller.h"
#include "model/first_order_filter.h"
#include "model/vehicle_params.h"

namespace yawlab {

struct SlipControllerConfig {
  double k3_per_s = 40.0;              // K3 (lambda per second)
  double phi3 = 0.02;                  // boundary layer of S3
  double max_brake_slip = 0.08;        // cap on |lambda_d| of a rear wheel
  double max_front_brake_slip = 0.08;  // cap on |lambda_d| of a front wheel
  double slip_filter_time_constant_s = 0.02;
  double min_yaw_moment_Nm = 10.0;      // below this no wheel is braked
  double front_share_oversteer = 0.0;   // share of the moment on the outer front wheel
  double front_share_understeer = 0.0;  // share of the moment on the inner front wheel
  double MaxSlip(int wheel) const { return IsFront(wheel) ? max_front_brake_slip : max_brake_slip; }
};

// What the lower layer needs besides the measurements: the upper layer's sideslip estimate and
// the road-wheel angle (for each wheel's slip angle), and the friction belief.
struct LowerLayerContext {
  double beta_rad = 0;
  double delta_front_rad = 0;
  double mu = 1;
};

class SlipController {
 public:
  SlipController(const VehicleParamsd& nominal, const SlipControllerConfig& config);
  void Reset();
  // Brake torques (N*m, >= 0, order fl, fr, rl, rr) for the yaw moment mz_Nm; fills lambda_d of
  // the braked wheels in `diagnostics`.
  std::array<double, kNumWheels> Step(double mz_Nm, const Measurement& m,
                                      const LowerLayerContext& context, double dt_s,
                                      ControllerDiagnostics* diagnostics);
  const SlipControllerConfig& config() const { return config_; }

 private:
  VehicleParamsd p_;
  SlipControllerConfig config_;
  std::array<double, kNumWheels> lambda_d_filtered_{};
  std::array<double, kNumWheels> lambda_d_raw_{};
  std::array<bool, kNumWheels> active_{};
  FirstOrderBlend blend_;
};

}  // namespace yawlab
