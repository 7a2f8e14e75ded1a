// Phase-plane coordination of AFS and DYC (paper eqs. 50-51).
//   chi = |c_bd*beta_dot + c_b*beta|   (c_bd = 2.4979 s, c_b = 9.549: the boundary through
//                                      beta = 6 deg and beta_dot = 0.4 rad/s)
//   rho = clamp((chi - chi_low)/(chi_high - chi_low), 0, 1)
// [decision] (CONTROL.md) eq. 51 prints -5*chi + 5 for the middle band, which jumps at both ends;
// the continuous ramp above replaces it. rho = 0: AFS only; rho = 1: DYC only.
#pragma once

#include <algorithm>
#include <cmath>

namespace yawlab {

struct CoordinationConfig {
  double beta_dot_coefficient_s = 2.4979;
  double beta_coefficient = 9.549;
  double chi_low = 0.8;
  double chi_high = 1.0;
  bool rho_fixed = false;  // ablations: rho held at rho_fixed_value (0 = AFS only, 1 = DYC only)
  double rho_fixed_value = 0.0;

  double Chi(double beta_rad, double beta_dot_radps) const {
    return std::abs(beta_dot_coefficient_s * beta_dot_radps + beta_coefficient * beta_rad);
  }
  double Rho(double chi) const {
    if (rho_fixed) return rho_fixed_value;
    return std::clamp((chi - chi_low) / (chi_high - chi_low), 0.0, 1.0);
  }
};

}  // namespace yawlab
