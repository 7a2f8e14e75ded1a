// Phase-plane coordination of AFS and DYC (paper eqs. 50-51).
//   chi = |c_bd*beta_dot + c_b*beta| = |beta_dot/beta_dot_max + beta/beta_max|
//   rho = clamp((chi - chi_low)/(chi_high - chi_low), 0, 1)
// The paper's coefficients c_bd = 2.4979 s, c_b = 9.549 put the boundary chi = 1 through
// beta = 6 deg and beta_dot = 0.4 rad/s, constants of the paper's car (boundary "fixed").
// [decision] boundary "vehicle" (the default) derives both from the vehicle and the friction
// belief: beta_max is the rear axle's peak slip angle of eq. 28 at its static load,
//   beta_max = 2*mu*Fz_rear / C_rear          (C_rear = 2*C_alpha, the axle's stiffness)
// (beyond it the rear axle cannot add the force that holds the car: the sideslip diverges), and
// beta_dot_max is the rate at which the linear axles remove a sideslip of beta_max,
//   beta_dot_max = beta_max * (C_front + C_rear) / (m*vx)
// (the sideslip mode's rate of the linear bicycle model). For the paper's car at mu = 1 and
// 80 km/h: beta_max = 8.9 deg, beta_dot_max = 0.88 rad/s.
// [decision] (eq. 51) the paper prints -5*chi + 5 for the middle band, which jumps at both ends;
// the continuous ramp above replaces it. rho = 0: AFS only; rho = 1: DYC only.
#pragma once

#include <algorithm>
#include <cmath>

#include "model/vehicle_params.h"

namespace yawlab {

enum class PhasePlaneBoundary { kVehicle, kFixed };
const char* PhasePlaneBoundaryName(PhasePlaneBoundary boundary);

struct PhasePlaneCoefficients {
  double beta_dot_coefficient_s;  // 1/beta_dot_max
  double beta_coefficient;        // 1/beta_max
};
// The "vehicle" boundary above at friction mu and speed vx.
PhasePlaneCoefficients VehiclePhasePlane(const VehicleParamsd& p, double mu, double vx_mps);

struct CoordinationConfig {
  PhasePlaneBoundary boundary = PhasePlaneBoundary::kVehicle;
  double beta_dot_coefficient_s = 2.4979;  // "fixed" only
  double beta_coefficient = 9.549;         // "fixed" only
  double chi_low = 0.8;
  double chi_high = 1.0;
  bool rho_fixed = false;  // ablations: rho held at rho_fixed_value (0 = AFS only, 1 = DYC only)
  double rho_fixed_value = 0.0;

  // The coefficients in force: the fixed ones, or the vehicle's at (mu, vx).
  PhasePlaneCoefficients Coefficients(const VehicleParamsd& p, double mu, double vx_mps) const {
    return boundary == PhasePlaneBoundary::kFixed
               ? PhasePlaneCoefficients{beta_dot_coefficient_s, beta_coefficient}
               : VehiclePhasePlane(p, mu, vx_mps);
  }
  static double Chi(const PhasePlaneCoefficients& c, double beta_rad, double beta_dot_radps) {
    return std::abs(c.beta_dot_coefficient_s * beta_dot_radps + c.beta_coefficient * beta_rad);
  }
  double Rho(double chi) const {
    if (rho_fixed) return rho_fixed_value;
    return std::clamp((chi - chi_low) / (chi_high - chi_low), 0.0, 1.0);
  }
};

inline PhasePlaneCoefficients VehiclePhasePlane(const VehicleParamsd& p, double mu, double vx_mps) {
  const double l = p.wheelbase_m();
  const double rear_load = p.mass_kg * p.gravity_mps2 * p.cg_to_front_axle_m / l;
  const double c_rear_axle = 2.0 * p.rear_cornering_stiffness_N_per_rad;
  const double beta_max = 2.0 * std::max(mu, 0.05) * rear_load / c_rear_axle;
  const double vx = std::max(vx_mps, p.min_speed_mps);
  // Both axles' stiffness (2 * c_axle when they are alike).
  const double c_both_axles =
      2.0 * p.front_cornering_stiffness_N_per_rad + 2.0 * p.rear_cornering_stiffness_N_per_rad;
  const double beta_dot_max = beta_max * c_both_axles / (p.mass_kg * vx);
  return {1.0 / beta_dot_max, 1.0 / beta_max};
}

inline const char* PhasePlaneBoundaryName(PhasePlaneBoundary boundary) {
  return boundary == PhasePlaneBoundary::kFixed ? "fixed" : "vehicle";
}

}  // namespace yawlab
