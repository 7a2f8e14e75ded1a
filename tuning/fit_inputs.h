// The fit's exogenous inputs beyond the trace's columns, templated like the model (double for
// simulations, ceres::Jet for derivatives): the steering actuator's transport delay on the
// logged steering, and in prescribed-speed mode the drive and brake torques the measured speed
// implies. Used by IntegrateRows (tuning/fit.cc).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/dynamics.h"
#include "model/state.h"
#include "model/vehicle_params.h"

namespace yawlab {

// The logged steering (in the column's own unit) at t_s - delay: linear between rows, the first
// row's value before the log starts and the last row's after it. Its derivative in `delay` is
// minus the row interval's slope, so a free delay has a gradient.
template <class T>
T DelayedSteer(const std::vector<double>& t, const std::vector<double>& steer, double t_s,
               const T& delay) {
  using std::floor;
  const double when = t_s - ToDouble(delay);
  if (when <= t.front()) return T(steer.front());
  if (when >= t.back()) return T(steer.back());
  const size_t j = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), when) - t.begin()) - 1;
  const double slope = (steer[j + 1] - steer[j]) / (t[j + 1] - t[j]);
  return T(steer[j]) + (T(t_s - t[j]) - delay) * T(slope);
}

// Prescribed-speed mode: the measured speed's slope dvx_dt implies the longitudinal force
// (eq. 1: sum F_x = m*(vx_dot - vy*r) + F_aero). What the steered lateral forces already give in
// x (-F_s*sin(delta)) is taken off; the rest is the tires' longitudinal force. Each wheel also
// spins up with the car (I_w*omega_dot = T - R_w*F_t, omega_dot = vx_dot/R_w). Accelerating (the
// tires' force >= 0), the driven wheels (VehicleParams::driven_axle) share it, the others roll
// along; decelerating, every wheel brakes, in proportion to its static load, or with `brakes`
// false (FitOptions::prescribed_brakes) every wheel rolls along (no tire force: the deceleration
// is the measured speed's alone). Sets u's drive and brake torques; `delta_front` is the front
// road-wheel angle (after the actuator).
template <class T>
void PrescribedSpeedTorques(const State<T>& x, const T& delta_front, double dvx_dt,
                            const VehicleParams<T>& p, bool brakes, Input<T>* u) {
  using std::abs;
  const T& vx = x[kVx];
  const T aero =
      T(0.5) * p.air_density_kg_per_m3 * p.drag_coefficient * p.frontal_area_m2 * vx * abs(vx);
  const T fx_body = p.mass_kg * (T(dvx_dt) - x[kVy] * x[kR]) + aero;
  T sin_front, cos_front, sin_rear, cos_rear;
  SinCosSmall(T(delta_front + p.front_roll_steer_rad_per_rad * x[kPhi]), &sin_front, &cos_front);
  SinCosSmall(T(p.rear_roll_steer_rad_per_rad * x[kPhi]), &sin_rear, &cos_rear);
  const T lateral_x =
      -(x[kFs + kFl] + x[kFs + kFr]) * sin_front - (x[kFs + kRl] + x[kFs + kRr]) * sin_rear;
  const T tire_force = fx_body - lateral_x;  // sum of F_t (cos(delta) ~ 1)
  const T spin_torque = p.wheel_inertia_kgm2 * T(dvx_dt) / p.wheel_radius_m;  // per wheel
  const T& rw = p.wheel_radius_m;
  if (tire_force >= T(0.0)) {
    int driven = 0;
    for (int i = 0; i < kNumWheels; ++i) driven += IsDrivenWheel(p.driven_axle, i) ? 1 : 0;
    // The rolling wheels' spin-up is a (small) braking tire force the driven ones make up.
    const T per_driven =
        (tire_force + T(static_cast<double>(kNumWheels - driven)) * spin_torque / rw) /
        T(static_cast<double>(driven));
    for (int i = 0; i < kNumWheels; ++i) {
      u->drive_torque_Nm[i] =
          IsDrivenWheel(p.driven_axle, i) ? spin_torque + rw * per_driven : T(0.0);
      u->brake_torque_Nm[i] = T(0.0);
    }
  } else {
    const T l = p.cg_to_front_axle_m + p.cg_to_rear_axle_m;
    for (int i = 0; i < kNumWheels; ++i) {
      const T share = (IsFront(i) ? p.cg_to_rear_axle_m : p.cg_to_front_axle_m) / (T(2.0) * l);
      const T brake = -(spin_torque + (brakes ? rw * tire_force * share : T(0.0)));
      u->drive_torque_Nm[i] = T(0.0);
      u->brake_torque_Nm[i] = brake > T(0.0) ? brake : T(0.0);
    }
  }
}

}  // namespace yawlab
