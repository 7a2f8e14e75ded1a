#include "control/observer.h"

#include <algorithm>
#include <cmath>

#include "control/nominal_model.h"
#include "model/tire.h"

namespace yawlab {

SideslipObserver::SideslipObserver(const VehicleParamsd& nominal, const ObserverConfig& config)
    : p_(nominal), config_(config) {}

void SideslipObserver::Reset() {
  started_ = false;
  beta_ = 0.0;
  last_r_ = 0.0;
  yaw_accel_ = 0.0;
  last_tan_alpha_rear_ = 0.0;
}

ObserverOutput SideslipObserver::Update(const Measurement& m, double mz_brake_Nm, double mu,
                                        double dt_s) {
  ObserverOutput out;
  const double r = m.yaw_rate_radps;
  if (started_) {
    const double raw = (r - last_r_) / dt_s;
    yaw_accel_ += yaw_accel_blend_(dt_s, config_.yaw_accel_time_constant_s) * (raw - yaw_accel_);
  }
  started_ = true;
  last_r_ = r;
  out.yaw_accel_radps2 = yaw_accel_;

  const double vx = m.vx_mps;
  if (vx < config_.min_speed_mps) {
    beta_ = 0.0;
    return out;
  }
  const double a = p_.cg_to_front_axle_m, b = p_.cg_to_rear_axle_m, l = a + b;
  // Axle forces from the measured motion (m*ay = Fyf + Fyr, Izz*r_dot = a*Fyf - b*Fyr + Mz).
  out.fy_rear_N = (a * p_.mass_kg * m.ay_mps2 - p_.yaw_inertia_kgm2 * yaw_accel_ + mz_brake_Nm) / l;
  out.fy_front_N = p_.mass_kg * m.ay_mps2 - out.fy_rear_N;
  // Rear slip angle from the nominal Dugoff tires at their loads (lateral transfer from ay) and
  // measured slip ratios: the force is monotone in tan(alpha), so a safeguarded secant finds it.
  const AxleLoads loads = NominalAxleLoads(p_, m.ax_mps2);
  const double transfer = (1.0 - p_.front_roll_stiffness_ratio) * p_.mass_kg * m.ay_mps2 *
                          p_.cg_height_m / p_.track_width_m;
  const double load[2] = {std::max(0.5 * loads.rear_N + transfer, 0.0),
                          std::max(0.5 * loads.rear_N - transfer, 0.0)};
  double slip[2];
  for (int k = 0; k < 2; ++k) {
    const int i = k == 0 ? kRl : kRr;
    const double v = std::max(vx + (k == 0 ? 0.5 : -0.5) * p_.track_width_m * r, 0.5);
    const double rim = p_.wheel_radius_m * m.omega_radps[i];
    slip[k] = rim < v ? rim / v - 1.0 : 1.0 - v / rim;
  }
  const DugoffParams<double> tire = AxleTire(p_, false);  // the rear axle
  const auto axle_force = [&](double tan_alpha) {
    return DugoffForces(tire, slip[0], tan_alpha, load[0], mu, vx).lateral_N +
           DugoffForces(tire, slip[1], tan_alpha, load[1], mu, vx).lateral_N;
  };
  const double target = out.fy_rear_N;
  // Utilisation against what the axle can give at these slip ratios (a braked wheel gives less):
  // near 1 the inverse carries no information, and beyond it none at all.
  const double t_max = std::tan(1.2);          // beyond 1.2 rad nothing is informative
  const double available = axle_force(t_max);  // Dugoff is odd in tan(alpha)
  const double use = available > 0.0 ? std::min(std::abs(target) / available, 1.0) : 1.0;
  out.model_weight = config_.saturation_weighting ? 1.0 - use * use : (use < 1.0 ? 1.0 : 0.0);
  // Newton steps from the last sample's answer, the slope by a forward difference, kept inside a
  // bracket that shrinks with every evaluation (the force is monotone in tan(alpha)).
  double lo = -t_max, hi = t_max, t = std::clamp(last_tan_alpha_rear_, lo, hi);
  constexpr double kStep = 1e-6;
  // Beyond what the axle can give the inverse has no answer and the model's weight is zero: keep
  // the last slip angle instead of searching for one.
  for (int it = 0; it < 20 && out.model_weight > 0.0; ++it) {
    const double ft = axle_force(t) - target;
    if (std::abs(ft) <= 1.0) break;  // 1 N
    if (ft < 0)
      lo = t;
    else
      hi = t;
    const double slope = (axle_force(t + kStep) - target - ft) / kStep;
    double next = slope > 0.0 ? t - ft / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    t = next;
  }
  last_tan_alpha_rear_ = t;
  out.beta_model_rad = b * r / vx - std::atan(t);

  // Kinematics: beta_dot = ay/vx - r - beta*ax/vx - beta^2*r (from vy = vx*tan(beta) to second
  // order in beta), then the complementary correction toward the model.
  const double kinematic = m.ay_mps2 / vx - r - beta_ * m.ax_mps2 / vx - beta_ * beta_ * r;
  out.beta_dot_radps =
      kinematic + out.model_weight * (out.beta_model_rad - beta_) / config_.blend_time_constant_s;
  beta_ += dt_s * out.beta_dot_radps;
  out.beta_rad = beta_;
  return out;
}

double YawMomentOfBrakes(const VehicleParamsd& p, const ActuatorCommand& applied) {
  const auto& t = applied.brake_torque_Nm;
  return 0.5 * p.track_width_m * (t[kFr] + t[kRr] - t[kFl] - t[kRl]) / p.wheel_radius_m;
}

}  // namespace yawlab
