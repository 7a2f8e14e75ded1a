// What the controllers believe about the car: the nominal (Table 1) bicycle model of the upper
// layer (paper eqs. 25-30) with the parabolic tire of eq. 28, axle loads from the measured ax, and
// the pure-slip Dugoff inverse of the lower layer (eq. 52 -> lambda_d). Plain double; every
// controller, the observer and the MAC baseline use these, so the plant's truth never leaks in.
//
// Eq. 28 [decision] (docs/controller.md, "Nominal model"): the paper drops an alpha^2. The axle
// force used here is
//   F(alpha) = C*alpha - sign(alpha)*C^2*alpha^2/(4*mu*Fz)   for |alpha| < 2*mu*Fz/C
//            = sign(alpha)*mu*Fz                             otherwise,
// with the axle stiffness C = 2*C_alpha (two tires) and the axle load Fz, so the peak mu*Fz is
// reached at alpha = 2*mu*Fz/C with zero slope.
// Slip angles (eq. 29): alpha_f = delta_f - beta - a*r/vx, alpha_r = -beta + b*r/vx.
#pragma once

#include "model/vehicle_params.h"

namespace yawlab {

// Eq. 28 (corrected) for one axle.
double ParabolicAxleForce(double alpha_rad, double axle_stiffness_N_per_rad, double axle_load_N,
                          double mu);
// Its slope dF/dalpha (>= 0), for linearisations and Newton steps.
double ParabolicAxleSlope(double alpha_rad, double axle_stiffness_N_per_rad, double axle_load_N,
                          double mu);
// Inverse of eq. 28 on its rising branch: the slip angle that gives `force_N` (clamped to
// |force| <= mu*Fz, which returns the peak angle).
double ParabolicAxleSlipAngle(double force_N, double axle_stiffness_N_per_rad, double axle_load_N,
                              double mu);

struct AxleLoads {
  double front_N;
  double rear_N;
};
// Static loads plus longitudinal transfer m*ax*h/l (braking, ax < 0, loads the front axle).
AxleLoads NominalAxleLoads(const VehicleParamsd& p, double ax_mps2);

// The upper layer's f_hat and axle forces at (beta, r, vx, delta_f) with friction belief mu.
struct BicycleForces {
  double alpha_front_rad, alpha_rear_rad;
  double fy_front_N, fy_rear_N;
  double f1_radps;   // -r + (Fyf + Fyr)/(m*vx)          (eq. 30)
  double f2_radps2;  // (a*Fyf - b*Fyr)/Izz
};
BicycleForces NominalBicycleForces(const VehicleParamsd& p, double beta_rad, double r_radps,
                                   double vx_mps, double delta_front_rad, double ax_mps2,
                                   double mu);

// Desired braking slip (lambda_d < 0) for a desired longitudinal force magnitude on one wheel,
// from the nominal Dugoff model at that wheel's load, tan(slip angle), friction and speed
// (the inverse is monotone on lambda in [-1, 0]). Closed-form pure-slip start, then Newton steps on
// the full combined-slip Dugoff force; `previous` (the last sample's answer, or 0) is used as the
// start when it is closer. Returns a value in [-cap, 0]. `front`: the wheel's axle (its tire).
double DugoffBrakingSlipFor(const VehicleParamsd& p, bool front, double force_magnitude_N,
                            double load_N, double tan_alpha, double mu, double vx_mps, double cap,
                            double previous);

}  // namespace yawlab
