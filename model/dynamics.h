// The nonlinear 8-DOF vehicle model of the paper (section 2.1, eqs. 1-19), written once and
// templated on the scalar: the simulator runs it on double, the Ceres fitter on ceres::Jet.
//
// Axes (docs/model.md, "Axes and signs"): SAE body axes, x forward, y right, z down. Positive yaw
// rate r and positive steer turn right. The left wheels sit at y = -T/2, the right ones at +T/2;
// front at x = a, rear at -b. Positive roll phi is right side down: a right turn (ay > 0) rolls the
// body left (phi < 0).
//
// Body (I_xz = 0, Assumption 1):
//   m*vx_dot  = m*vy*r + sum(F_x) - F_aero                                          (1)
//   [m, ms*hs; ms*hs, Ixx] [vy_dot; p_dot] =
//       [-m*vx*r + sum(F_y); -ms*hs*vx*r + ms*g*hs*sin(phi) - K_theta*phi - C_theta*p]  (2), (4)
//   Izz*r_dot = a*(F_yfl + F_yfr) - b*(F_yrl + F_yrr) + T/2*((F_xfl + F_xrl) - (F_xfr + F_xrr)) (3)
//   phi_dot   = p                                                                    (6)
//   F_aero    = 0.5*rho_a*C_d*A_f*vx*|vx|                                            (7)
//   X_dot = vx*cos(psi) - vy*sin(psi), Y_dot = vx*sin(psi) + vy*cos(psi), psi_dot = r
// Tires:
//   steer (roll steer, eqs. 10-11): delta_f = delta + K_rsf*phi, delta_r = K_rsr*phi
//   wheel-centre velocity (u, v) = (vx - r*y_i, vy + r*x_i), rotated into the wheel frame:
//   v_xw = u*cos(delta) + v*sin(delta) (eq. 17), v_yw = -u*sin(delta) + v*cos(delta)
//   tan(alpha) = -v_yw / max(|v_xw|, v_min): exactly tan of eq. 16, without an atan
//   slip ratio (eq. 15): Rw*omega/v - 1 when braking, 1 - v/(Rw*omega) when driving
//   Dugoff forces (eqs. 12-14, model/tire.h); tire frame to body frame (eqs. 8-9):
//   F_x = F_t*cos(delta) - F_s*sin(delta), F_y = F_t*sin(delta) + F_s*cos(delta)
//   each axle has its own stiffnesses (front_/rear_cornering_stiffness_N_per_rad, ..._N)
// Steering actuator: delta (the input) is the command after the transport delay; with
//   steering_lag_time_constant_s = tau > 0 the road wheels turn by the state delta_l,
//   delta_l_dot = (delta - delta_l) / tau; with tau = 0 by delta itself.
//   lateral lag (eq. 19): F_s_dot = (F_ss - F_s) / tau, tau = RL_y / max(|v_xw|, v_min)
//   loads (eq. 18), from the filtered ax_f, ay_f; lateral transfer dF = m*ay*h/T -
//   ms*g*hs*sin(phi)/T
//     F_zf{l,r} = m*g*b/(2l) - m*ax*h/(2l) +/- K_RSF*dF
//     F_zr{l,r} = m*g*a/(2l) + m*ax*h/(2l) +/- (1 - K_RSF)*dF,  each clamped at >= 0
// Wheels:
//   Iw*omega_dot = T_drive - T_brake - Rw*F_t, T_brake >= 0 a magnitude; a wheel does not spin
//   backwards (omega <= 0 with a negative net torque gives omega_dot = 0).
// Load-transfer filter: ax_f_dot = (ax - ax_f)/tau_a, ay_f_dot = (ay - ay_f)/tau_a, with the
//   instantaneous ax = vx_dot - vy*r, ay = vy_dot + vx*r.
//
// [decision]s (docs/model.md, "Modelling decisions"), all here:
// - Rear axle longitudinal transfer is + m*ax*h/(2l): the paper prints the front's sign, a typo
//   (braking, ax < 0, moves load to the front axle).
// - Wheel spin with a brake torque magnitude (the paper's eq. 5 writes +T_b), no backward spin.
// - Dugoff with |lambda| (model/tire.h).
// - Every division by a speed uses max(|v|, v_min), v_min = min_speed_mps (0.5 m/s).
// - The filtered accelerations ax_f, ay_f in eq. 18 (model/state.h), time constant 0.02 s.
// - hs in eqs. 2 and 4 is Table 1's h_c; h is the CG height of eq. 18.
#pragma once

#include <cmath>

#include "model/state.h"
#include "model/tire.h"
#include "model/vehicle_params.h"

namespace yawlab {

// sin and cos of an angle that is small in practice (roll, roll steer, road-wheel steer). Below
// kSmallAngle_rad a Taylor polynomial (terms to x^13, x^14; truncation error < 1e-15 at 0.5 rad)
// replaces the library calls, which dominate the cost of the right-hand side; it is polynomial,
// so it is exact under ceres::Jet too. Larger angles use the library.
inline constexpr double kSmallAngle_rad = 0.5;
template <class T>
inline void SinCosSmall(const T& x, T* sin_x, T* cos_x) {
  using std::abs;
  if (abs(x) < T(kSmallAngle_rad)) {
    const T x2 = x * x;
    *sin_x = x * (T(1.0) +
                  x2 * (T(-1.0 / 6) +
                        x2 * (T(1.0 / 120) +
                              x2 * (T(-1.0 / 5040) +
                                    x2 * (T(1.0 / 362880) +
                                          x2 * (T(-1.0 / 39916800) + x2 * T(1.0 / 6227020800)))))));
    *cos_x =
        T(1.0) +
        x2 * (T(-0.5) +
              x2 * (T(1.0 / 24) +
                    x2 * (T(-1.0 / 720) +
                          x2 * (T(1.0 / 40320) +
                                x2 * (T(-1.0 / 3628800) +
                                      x2 * (T(1.0 / 479001600) + x2 * T(-1.0 / 87178291200)))))));
  } else {
    using std::cos;
    using std::sin;
    *sin_x = sin(x);
    *cos_x = cos(x);
  }
}

// What the right-hand side needs of the parameters alone (products, quotients, the axles' tires):
// computed once per run by a caller that evaluates it thousands of times (the simulator), else per
// call. The same expressions either way, so the same values to the last bit.
template <class T>
struct DerivativeConstants {
  explicit DerivativeConstants(const VehicleParams<T>& p)
      : ms_hs(p.sprung_mass_kg * p.roll_arm_m),
        ms_hs_g(ms_hs * p.gravity_mps2),
        half_track(T(0.5) * p.track_width_m),
        m_over_2l(p.mass_kg / (T(2.0) * (p.cg_to_front_axle_m + p.cg_to_rear_axle_m))),
        front_static(m_over_2l * p.gravity_mps2 * p.cg_to_rear_axle_m),
        rear_static(m_over_2l * p.gravity_mps2 * p.cg_to_front_axle_m),
        tire_front(AxleTire(p, true)),
        tire_rear(AxleTire(p, false)),
        inv_relaxation_length(T(1.0) / p.relaxation_length_m),
        inv_wheel_inertia(T(1.0) / p.wheel_inertia_kgm2),
        aero(T(0.5) * p.air_density_kg_per_m3 * p.drag_coefficient * p.frontal_area_m2),
        inv_det(T(1.0) / (p.mass_kg * p.roll_inertia_kgm2 - ms_hs * ms_hs)),
        inv_filter_tau(T(1.0) / p.accel_filter_time_constant_s) {}

  T ms_hs;         // sprung mass * roll arm
  T ms_hs_g;       // ... * g
  T half_track;    // T/2
  T m_over_2l;     // m / (2 l)
  T front_static;  // static load of a front wheel
  T rear_static;   // ... of a rear wheel
  DugoffParams<T> tire_front, tire_rear;
  T inv_relaxation_length, inv_wheel_inertia;
  T aero;            // 0.5 rho_a C_d A_f
  T inv_det;         // 1 / det of the lateral-roll mass matrix of eqs. 2 and 4
  T inv_filter_tau;  // 1 / accel_filter_time_constant_s
};

// omega_dot of a wheel (a lane of wheels) under longitudinal tire force F_t: the only rate the
// torques enter. A wheel does not spin backwards.
template <class L, class T>
inline L WheelSpinRates(const L& omega, const L& drive_Nm, const L& brake_Nm,
                        const L& longitudinal_N, const T& wheel_radius_m,
                        const T& inv_wheel_inertia) {
  const L net_torque = drive_Nm - brake_Nm - wheel_radius_m * longitudinal_N;
  return Choose(
      BothTrue(omega <= T(0.0), net_torque < T(0.0)), [] { return L{}; },
      [&] { return L(net_torque * inv_wheel_inertia); });
}

// xdot = f(x, u, params), the parameters' constants `c` computed beforehand (from the same `p`).
// When `outputs` is not null it also receives the per-wheel forces and the instantaneous
// accelerations at this state. With `position_rates` false the rates of X, Y and psi are not
// written: a caller re-evaluating the same state with other inputs keeps them (they depend on the
// state alone).
template <class T>
void Derivative(const State<T>& x, const Input<T>& u, const VehicleParams<T>& p,
                const DerivativeConstants<T>& c, State<T>* xdot,
                VehicleOutputs<T>* outputs = nullptr, bool position_rates = true) {
  using std::abs;
  using std::cos;
  using std::sin;

  const T& vx = x[kVx];
  const T& vy = x[kVy];
  const T& r = x[kR];
  const T& phi = x[kPhi];
  const T& roll_rate = x[kP];

  const T m = p.mass_kg;
  const T& ms_hs = c.ms_hs;
  const T a = p.cg_to_front_axle_m;
  const T b = p.cg_to_rear_axle_m;
  const T& half_track = c.half_track;
  const T v_min = p.min_speed_mps;
  T sin_phi, cos_phi;
  SinCosSmall(phi, &sin_phi, &cos_phi);

  // Normal loads (eq. 18, rear sign corrected), from the filtered accelerations.
  const T lateral_transfer = (m * x[kAyF] * p.cg_height_m - c.ms_hs_g * sin_phi) / p.track_width_m;
  const T longitudinal_transfer = c.m_over_2l * x[kAxF] * p.cg_height_m;
  const T& front_static = c.front_static;
  const T& rear_static = c.rear_static;
  const T front_share = p.front_roll_stiffness_ratio;
  T load[kNumWheels] = {
      front_static - longitudinal_transfer + front_share * lateral_transfer,
      front_static - longitudinal_transfer - front_share * lateral_transfer,
      rear_static + longitudinal_transfer + (T(1.0) - front_share) * lateral_transfer,
      rear_static + longitudinal_transfer - (T(1.0) - front_share) * lateral_transfer};

  // Steering actuator lag: the road wheels follow the command through a first-order lag when its
  // time constant is positive, else exactly.
  const bool steer_lag = p.steering_lag_time_constant_s > T(0.0);
  const T& delta_road = steer_lag ? x[kSteerLag] : u.delta_rw_rad;
  // Steer angles with roll steer (eqs. 10-11): one sin/cos per axle.
  const T delta_front = delta_road + p.front_roll_steer_rad_per_rad * phi;
  const T delta_rear = p.rear_roll_steer_rad_per_rad * phi;
  T sin_front, cos_front, sin_rear, cos_rear;
  SinCosSmall(delta_front, &sin_front, &cos_front);
  SinCosSmall(delta_rear, &sin_rear, &cos_rear);

  // The wheels, an axle's at once where the scalar has lanes (model/lanes.h): wheels i, ..., i +
  // kLanes - 1 of one axle, left to right. Each wheel's values are the same to the bit either way.
  using Lane = typename TireLanes<T>::Lane;
  constexpr int kLanes = TireLanes<T>::kCount;
  const T side_y[kNumWheels] = {-half_track, half_track, -half_track, half_track};
  T fx[kNumWheels], fy[kNumWheels];
  for (int i = 0; i < kNumWheels; i += kLanes) {
    const bool front = IsFront(i);
    const T& sd = front ? sin_front : sin_rear;
    const T& cd = front ? cos_front : cos_rear;
    const T xi = front ? a : -b;
    const Lane u_i = vx - r * LoadLanes<Lane>(side_y, i);  // wheel-centre velocity in body axes
    const T v_i = vy + r * xi;
    const Lane v_xw = u_i * cd + v_i * sd;  // eq. 17
    const Lane v_yw = -u_i * sd + v_i * cd;
    const Lane speed = LaneMax(LaneAbs(v_xw), v_min);
    const Lane inv_speed = T(1.0) / speed;
    const Lane tan_alpha = -v_yw * inv_speed;  // tan of eq. 16

    // Slip ratio, eq. 15.
    const Lane omega = LoadLanes<Lane>(x.data() + kOmega, i);
    const Lane rim_speed = p.wheel_radius_m * omega;
    const Lane lambda = Choose(
        rim_speed < speed, [&] { return Lane(rim_speed * inv_speed - T(1.0)); },
        [&] { return Lane(T(1.0) - speed / LaneMax(rim_speed, v_min)); });

    Lane wheel_load = LoadLanes<Lane>(load, i);
    wheel_load = Choose(
        wheel_load < T(0.0), [] { return Lane{}; }, [&] { return wheel_load; });
    StoreLanes(wheel_load, i, load);
    const TireForces<Lane> f = DugoffForces(front ? c.tire_front : c.tire_rear, lambda, tan_alpha,
                                            wheel_load, LoadLanes<Lane>(u.mu.data(), i), vx);
    const Lane fs = LoadLanes<Lane>(x.data() + kFs, i);  // lagged lateral force (eq. 19)
    const Lane fx_i = f.longitudinal_N * cd - fs * sd;   // eq. 8
    const Lane fy_i = f.longitudinal_N * sd + fs * cd;   // eq. 9
    StoreLanes(fx_i, i, fx);
    StoreLanes(fy_i, i, fy);
    StoreLanes(Lane((f.lateral_N - fs) * speed * c.inv_relaxation_length), i, xdot->data() + kFs);
    StoreLanes(WheelSpinRates(omega, LoadLanes<Lane>(u.drive_torque_Nm.data(), i),
                              LoadLanes<Lane>(u.brake_torque_Nm.data(), i), f.longitudinal_N,
                              p.wheel_radius_m, c.inv_wheel_inertia),
               i, xdot->data() + kOmega);
    if (outputs != nullptr) {
      for (int k = 0; k < kLanes; ++k) {
        WheelForces<T>& w = outputs->wheel[i + k];
        w.normal_load_N = load[i + k];
        w.slip_ratio = LaneAt(lambda, k);
        w.tan_slip_angle = LaneAt(tan_alpha, k);
        w.steer_rad = front ? delta_front : delta_rear;
        w.wheel_speed_mps = LaneAt(v_xw, k);
        w.longitudinal_force_N = LaneAt(f.longitudinal_N, k);
        w.lateral_force_ss_N = LaneAt(f.lateral_N, k);
        w.force_x_N = fx[i + k];
        w.force_y_N = fy[i + k];
      }
    }
  }
  // The sums, in wheel order.
  T sum_fx = T(0.0), sum_fy = T(0.0);
  T fy_front = T(0.0), fy_rear = T(0.0), fx_left = T(0.0), fx_right = T(0.0);
  for (int i = 0; i < kNumWheels; ++i) {
    sum_fx += fx[i];
    sum_fy += fy[i];
    (IsFront(i) ? fy_front : fy_rear) += fy[i];
    (IsLeft(i) ? fx_left : fx_right) += fx[i];
  }

  const T aero_N = c.aero * vx * abs(vx);
  const T ax = (sum_fx - aero_N) / m;  // = vx_dot - vy*r
  const T mz_x = half_track * (fx_left - fx_right);

  // Coupled lateral and roll equations (2) and (4).
  const T rhs_lateral = -m * vx * r + sum_fy;
  const T rhs_roll = -ms_hs * vx * r + c.ms_hs_g * sin_phi - p.roll_stiffness_Nm_per_rad * phi -
                     p.roll_damping_Nms_per_rad * roll_rate;
  const T vy_dot = (p.roll_inertia_kgm2 * rhs_lateral - ms_hs * rhs_roll) * c.inv_det;
  const T p_dot = (m * rhs_roll - ms_hs * rhs_lateral) * c.inv_det;
  const T ay = vy_dot + vx * r;

  if (position_rates) {
    const T sin_psi = sin(x[kPsi]), cos_psi = cos(x[kPsi]);
    (*xdot)[kX] = vx * cos_psi - vy * sin_psi;
    (*xdot)[kY] = vx * sin_psi + vy * cos_psi;
    (*xdot)[kPsi] = r;
  }
  (*xdot)[kVx] = vy * r + ax;
  (*xdot)[kVy] = vy_dot;
  (*xdot)[kR] = (a * fy_front - b * fy_rear + mz_x) / p.yaw_inertia_kgm2;
  (*xdot)[kPhi] = roll_rate;
  (*xdot)[kP] = p_dot;
  (*xdot)[kAxF] = (ax - x[kAxF]) * c.inv_filter_tau;
  (*xdot)[kAyF] = (ay - x[kAyF]) * c.inv_filter_tau;
  (*xdot)[kSteerLag] =
      steer_lag ? (u.delta_rw_rad - x[kSteerLag]) / p.steering_lag_time_constant_s : T(0.0);

  if (outputs != nullptr) {
    outputs->ax_mps2 = ax;
    outputs->ay_mps2 = ay;
    outputs->yaw_moment_from_x_forces_Nm = mz_x;
  }
}

// xdot and outputs of Derivative at the same state and steer and friction, after only the drive or
// brake torques changed: every other rate and output depends on the state, the steer and mu alone,
// so only the wheel-spin rates are recomputed (from the tire forces in `outputs`), to the bit.
template <class T>
void UpdateWheelSpinRates(const State<T>& x, const Input<T>& u, const VehicleParams<T>& p,
                          const DerivativeConstants<T>& c, const VehicleOutputs<T>& outputs,
                          State<T>* xdot) {
  for (int i = 0; i < kNumWheels; ++i) {
    (*xdot)[kOmega + i] = WheelSpinRates(x[kOmega + i], u.drive_torque_Nm[i], u.brake_torque_Nm[i],
                                         outputs.wheel[i].longitudinal_force_N, p.wheel_radius_m,
                                         c.inv_wheel_inertia);
  }
}

// xdot = f(x, u, params), the parameters' constants computed for this call.
template <class T>
void Derivative(const State<T>& x, const Input<T>& u, const VehicleParams<T>& p, State<T>* xdot,
                VehicleOutputs<T>* outputs = nullptr) {
  Derivative(x, u, p, DerivativeConstants<T>(p), xdot, outputs);
}

// Straight running at speed_mps: wheels rolling freely (omega = vx/Rw), everything else 0.
template <class T>
State<T> InitialState(const VehicleParams<T>& p, const T& speed_mps) {
  State<T> x;
  x.fill(T(0.0));
  x[kVx] = speed_mps;
  for (int i = 0; i < kNumWheels; ++i) x[kOmega + i] = speed_mps / p.wheel_radius_m;
  return x;  // the lagged steer starts at 0: straight ahead
}

}  // namespace yawlab
