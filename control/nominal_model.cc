#include "control/nominal_model.h"

#include <algorithm>
#include <cmath>

#include "model/tire.h"

namespace yawlab {

double ParabolicAxleForce(double alpha_rad, double c, double load_N, double mu) {
  const double peak = mu * std::max(load_N, 0.0);
  if (peak <= 0.0) return 0.0;
  const double a = std::abs(alpha_rad);
  const double f = a < 2.0 * peak / c ? c * a - c * c * a * a / (4.0 * peak) : peak;
  return std::copysign(f, alpha_rad);
}

double ParabolicAxleSlope(double alpha_rad, double c, double load_N, double mu) {
  const double peak = mu * std::max(load_N, 0.0);
  if (peak <= 0.0) return 0.0;
  const double a = std::abs(alpha_rad);
  return a < 2.0 * peak / c ? c - c * c * a / (2.0 * peak) : 0.0;
}

double ParabolicAxleSlipAngle(double force_N, double c, double load_N, double mu) {
  const double peak = mu * std::max(load_N, 0.0);
  if (peak <= 0.0) return 0.0;
  const double ratio = std::min(std::abs(force_N) / peak, 1.0);
  // c*a - c^2 a^2/(4 peak) = F  =>  a = (2 peak / c) * (1 - sqrt(1 - F/peak))
  return std::copysign(2.0 * peak / c * (1.0 - std::sqrt(1.0 - ratio)), force_N);
}

AxleLoads NominalAxleLoads(const VehicleParamsd& p, double ax_mps2) {
  const double l = p.wheelbase_m();
  const double weight = p.mass_kg * p.gravity_mps2;
  const double transfer = p.mass_kg * ax_mps2 * p.cg_height_m / l;
  return {std::max(weight * p.cg_to_rear_axle_m / l - transfer, 0.0),
          std::max(weight * p.cg_to_front_axle_m / l + transfer, 0.0)};
}

BicycleForces NominalBicycleForces(const VehicleParamsd& p, double beta_rad, double r_radps,
                                   double vx_mps, double delta_front_rad, double ax_mps2,
                                   double mu) {
  const double vx = std::max(std::abs(vx_mps), p.min_speed_mps);
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
  const double c_front_axle = 2.0 * p.front_cornering_stiffness_N_per_rad;
  const double c_rear_axle = 2.0 * p.rear_cornering_stiffness_N_per_rad;
  const AxleLoads loads = NominalAxleLoads(p, ax_mps2);
  BicycleForces out;
  out.alpha_front_rad = delta_front_rad - beta_rad - a * r_radps / vx;
  out.alpha_rear_rad = -beta_rad + b * r_radps / vx;
  out.fy_front_N = ParabolicAxleForce(out.alpha_front_rad, c_front_axle, loads.front_N, mu);
  out.fy_rear_N = ParabolicAxleForce(out.alpha_rear_rad, c_rear_axle, loads.rear_N, mu);
  out.f1_radps = -r_radps + (out.fy_front_N + out.fy_rear_N) / (p.mass_kg * vx);
  out.f2_radps2 = (a * out.fy_front_N - b * out.fy_rear_N) / p.yaw_inertia_kgm2;
  return out;
}

double DugoffBrakingSlipFor(const VehicleParamsd& p, bool front, double force_magnitude_N,
                            double load_N, double tan_alpha, double mu, double vx_mps, double cap,
                            double previous) {
  if (force_magnitude_N <= 0.0 || load_N <= 0.0 || mu <= 0.0) return 0.0;
  const DugoffParams<double> tire = AxleTire(p, front);
  // Braking force magnitude minus the target at slip -s (s in [0, cap]).
  const auto residual = [&](double s) {
    return -DugoffForces(tire, -s, tan_alpha, load_N, mu, vx_mps).longitudinal_N -
           force_magnitude_N;
  };
  const double at_cap = residual(cap);
  if (at_cap <= 0.0) return -cap;  // the cap cannot deliver it: hold the cap [decision]
  // Closed-form pure-slip inverse (no slip angle, no speed reduction): F = C*s/(1-s) while
  // F <= mu*Fz/2, else s = 1/(1 + 4*C*(1 - F/(mu*Fz))/(mu*Fz)).
  const double c = tire.longitudinal_stiffness_N, peak = mu * load_N;
  const double f = std::min(force_magnitude_N, 0.999 * peak);
  double s = f <= 0.5 * peak ? f / (c + f) : 1.0 / (1.0 + 4.0 * c * (1.0 - f / peak) / peak);
  s = std::clamp(s, 0.0, cap);
  // Warm start: last sample's answer if it is closer.
  double rs = residual(s);
  if (previous < 0.0 && -previous <= cap) {
    const double rp = residual(-previous);
    if (std::abs(rp) < std::abs(rs)) {
      s = -previous;
      rs = rp;
    }
  }
  // Safeguarded secant/Newton on the bracket [lo, hi] (residual(lo) < 0 < residual(hi)).
  double lo = 0.0, hi = cap;
  if (rs < 0.0)
    lo = s;
  else
    hi = s;
  // The other end of the bracket seeds the secant (residual(0) = -target: no slip, no force).
  double s_prev = s == hi ? lo : hi, r_prev = s == hi ? -force_magnitude_N : at_cap;
  for (int it = 0; it < 8 && std::abs(rs) > 0.5; ++it) {
    double next = s - rs * (s - s_prev) / (rs - r_prev);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    s_prev = s;
    r_prev = rs;
    s = next;
    rs = residual(s);
    if (rs < 0.0)
      lo = s;
    else
      hi = s;
  }
  return -s;
}

}  // namespace yawlab
