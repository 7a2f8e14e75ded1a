// The 19-value state of the 8-DOF vehicle model and the inputs of its right-hand side.
//
// [decision] (docs/model.md, "State") The state carries, besides the 8 mechanical degrees of
// freedom (vx, vy, r, roll phi with its rate p, four wheel spins), the ground pose (X, Y, psi) for
// paths and cones, the four lagged lateral tire forces of eq. 19, the accelerations ax, ay used
// for load transfer, filtered with a first-order lag, and the road-wheel angle behind the steering
// actuator's lag. The filter breaks the algebraic loop of eq.
// 18 (loads depend on accelerations that depend on loads), so the right-hand side stays a pure
// function xdot = f(x, u, params), usable with double and with ceres::Jet alike.
#pragma once

#include <array>

namespace yawlab {

// Wheel order everywhere (arrays, CSV columns, configs): front-left, front-right, rear-left,
// rear-right.
enum Wheel : int { kFl = 0, kFr = 1, kRl = 2, kRr = 3 };
inline constexpr int kNumWheels = 4;
inline constexpr const char* kWheelNames[kNumWheels] = {"fl", "fr", "rl", "rr"};
inline constexpr bool IsLeft(int wheel) { return wheel == kFl || wheel == kRl; }
inline constexpr bool IsFront(int wheel) { return wheel == kFl || wheel == kFr; }

// Index of each state value. SAE body axes: x forward, y right, z down; positive yaw rate and
// positive steer turn right; positive roll is right side down (a right turn rolls the body left,
// phi < 0).
enum StateIndex : int {
  kX = 0,          // ground position, m
  kY = 1,          // ground position, m (to the right of the initial heading)
  kPsi = 2,        // heading, rad
  kVx = 3,         // body longitudinal speed, m/s
  kVy = 4,         // body lateral speed, m/s
  kR = 5,          // yaw rate, rad/s
  kPhi = 6,        // roll angle, rad
  kP = 7,          // roll rate, rad/s
  kOmega = 8,      // kOmega + wheel: wheel spin, rad/s
  kFs = 12,        // kFs + wheel: lagged lateral tire force in the wheel frame, N (eq. 19)
  kAxF = 16,       // filtered longitudinal acceleration for load transfer, m/s^2
  kAyF = 17,       // filtered lateral acceleration for load transfer, m/s^2
  kSteerLag = 18,  // front road-wheel angle behind the steering actuator's lag, rad (used only
                   // when steering_lag_time_constant_s > 0; else it stays constant)
  kStateSize = 19
};

inline constexpr const char* kStateNames[kStateSize] = {"x_m",
                                                        "y_m",
                                                        "psi_rad",
                                                        "vx_mps",
                                                        "vy_mps",
                                                        "yaw_rate_radps",
                                                        "roll_rad",
                                                        "roll_rate_radps",
                                                        "omega_fl_radps",
                                                        "omega_fr_radps",
                                                        "omega_rl_radps",
                                                        "omega_rr_radps",
                                                        "fs_fl_N",
                                                        "fs_fr_N",
                                                        "fs_rl_N",
                                                        "fs_rr_N",
                                                        "ax_filtered_mps2",
                                                        "ay_filtered_mps2",
                                                        "delta_lagged_rad"};

template <class T>
using State = std::array<T, kStateSize>;
using Stated = State<double>;

// What drives the right-hand side besides the state. Held constant over one integration step
// (zero-order hold), which is how the controller and the road are sampled.
template <class T>
struct Input {
  // Front road-wheel angle command: driver's steer / ratio + AFS correction, after the steering
  // actuator's transport delay (the caller's: it needs the command's history) and before its lag
  // (the model's, state kSteerLag).
  T delta_rw_rad = T(0.0);
  std::array<T, kNumWheels> drive_torque_Nm{};  // drive torque on each wheel (0 when coasting)
  std::array<T, kNumWheels> brake_torque_Nm{};  // brake torque magnitude on each wheel, >= 0
  std::array<T, kNumWheels> mu{};               // tire-road friction under each wheel
};
using Inputd = Input<double>;

// Per-wheel quantities the right-hand side computes on the way (for logging, controllers'
// truth-mode ablations and tests). Filled only when asked for.
template <class T>
struct WheelForces {
  T normal_load_N;         // F_z (eq. 18), clamped at >= 0
  T slip_ratio;            // lambda (eq. 15): < 0 braking, > 0 driving
  T tan_slip_angle;        // tan(alpha) (eq. 16), computed without atan
  T steer_rad;             // delta_i (eqs. 10-11)
  T wheel_speed_mps;       // v_xw (eq. 17): wheel-frame longitudinal speed of the wheel centre
  T longitudinal_force_N;  // F_t (eq. 12), wheel frame
  T lateral_force_ss_N;    // F_ss: steady-state Dugoff lateral force, before the lag of eq. 19
  T force_x_N;             // F_x (eq. 8), body frame
  T force_y_N;             // F_y (eq. 9), body frame
};

template <class T>
struct VehicleOutputs {
  std::array<WheelForces<T>, kNumWheels> wheel;
  T ax_mps2;                      // instantaneous body-frame acceleration at the CG: vx_dot - vy*r
  T ay_mps2;                      // vy_dot + vx*r
  T yaw_moment_from_x_forces_Nm;  // the T/2 * (...) term of eq. 3 (eq. 27)
};

}  // namespace yawlab
