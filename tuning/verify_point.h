// What the gain-bound verifier (tuning/verify.h) computes at one state: the sliding-condition
// requirement of each surface (the upper layer's two, a braked wheel's slip) and the split of a
// worst case's model error into its parts. Used by verify.cc alone.
#pragma once

#include <array>

#include "control/controller.h"
#include "control/msmc.h"
#include "control/nominal_model.h"
#include "model/state.h"
#include "model/vehicle_params.h"
#include "tuning/verify.h"

namespace yawlab::verify_detail {

// numerator / denominator, infinite where the denominator is not positive.
double SafeRatio(double numerator, double denominator);

// beta = atan2(vy, vx) and its derivative, as the simulator's truth.
void BetaAndRate(const Stated& x, const Stated& xd, double* beta, double* beta_dot);

// Upper layer at one state.
// ---------------------------------------------------------------------------------------------
// Upper layer at one state.
struct UpperInputs {
  double beta_dot_radps, yaw_accel_radps2;  // true plant
  double vx_true_mps;
  double u1_N, u2_Nm;  // applied, in the controller's units
  BicycleForces fhat;  // the controller's nominal model
  double vx_controller_mps;
  double zeta1_radps, zeta2_radps2;
};

struct UpperResult {
  double e[2], z[2];
  double delta[2][2];
  double requirement[2], requirement_no_eta[2], off_diagonal[2];
};

UpperResult EvaluateUpper(const VehicleParamsd& nominal, const VehicleParamsd& plant,
                          const MsmcConfig& c, double margin, const UpperInputs& in);

// Lower layer at one braked wheel.
// ---------------------------------------------------------------------------------------------
// Lower layer at one braked wheel.
struct SlipTruth {
  const VehicleParamsd* plant;
  const Stated* x;
  const Stated* xd;
  const VehicleOutputs<double>* out;
  double drive_torque_Nm;
  double front_steer_rate_radps;  // driver's road-wheel angle rate (front wheels only)
};

struct SlipEstimate {  // what the slip controller sees (slip_controller.cc)
  const VehicleParamsd* nominal;
  double vx_mps, yaw_rate_radps, ax_mps2, ay_mps2, omega_radps;
  double beta_rad, delta_front_rad, mu;
  double lambda_d_dot_per_s;
};

struct SlipResult {
  bool valid = false;
  double lambda_true = 0.0, lambda_hat = 0.0;
  double e = 0.0, delta = 0.0, z = 0.0;
  double requirement = 0.0, requirement_no_eta = 0.0;
};

// The controller's measured slip of wheel i (eq. 15 with its wheel-speed estimate).
double ControllerSlip(const VehicleParamsd& n, int i, double vx_mps, double r_radps,
                      double omega_radps, double* v_hat);

// U2 as applied, through the controller's own brake model: the yaw moment (eq. 27) its nominal
// tire model gives the braked wheels at their measured slips.
double NominalBrakeYawMoment(const SlipEstimate& base, const Measurement* m, const Stated* x,
                             const std::array<double, kNumWheels>& brake_Nm);

SlipResult EvaluateSlip(int i, const SlipTruth& t, const SlipEstimate& s, double margin);

// ---------------------------------------------------------------------------------------------
// What a worst case is made of, kept to split its model error afterwards (upper surfaces).
struct UpperSnapshot {
  bool valid = false;
  Stated x{};
  Inputd u;
  VehicleParamsd plant, nominal;
  double delta_driver_rad = 0, beta_used_rad = 0, yaw_rate_radps = 0, vx_mps = 0, ax_mps2 = 0,
         mu = 0, u1_N = 0, u2_Nm = 0;
};

// The same by reference, copied only when a maximum moves.
struct SnapshotSource {
  const Stated* x;
  const Inputd* u;
  const VehicleParamsd* plant;
  const VehicleParamsd* nominal;
  double delta_driver_rad, beta_used_rad, yaw_rate_radps, vx_mps, ax_mps2, mu, u1_N, u2_Nm;

  UpperSnapshot Take() const {
    return {true,   *x,      *u, *plant, *nominal, delta_driver_rad, beta_used_rad, yaw_rate_radps,
            vx_mps, ax_mps2, mu, u1_N,   u2_Nm};
  }
};

// e_j = (y0 - y1) + (y1 - y2 - G U1) + (y2 - y3 - G U2) + (f_hat(beta) - f_hat(beta_used))
//       + (y3 - f_hat(beta)),
// y0 the plant, y1 with the lateral forces at their steady state, y2 that without the AFS angle,
// y3 that with every wheel rolling freely (no brake slip); the parts go to *p.
void SplitModelError(const UpperSnapshot& s, int j, VerifyPoint* p);

}  // namespace yawlab::verify_detail
