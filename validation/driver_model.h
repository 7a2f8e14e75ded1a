// Closed-loop drivers for the standard tests (docs/validation.md, "The driver model"), as
// sim/simulator.h `Driver`s: the simulator samples them at every plant step and holds their
// command over the step.
//
// SpeedHolder: a PI on the drive torque (per driven wheel; the model drives all four):
//   T = T_ff + kp * (v_target - vx) + ki * integral(v_target - vx) dt,  clamped to [T_min, T_max]
// T_ff is the aerodynamic drag at the target speed (0.5 * rho_a * C_d * A_f * v^2 * R_w / 4),
// from the nominal vehicle, so a straight run starts without a transient. The integral is frozen
// while the output is clamped (anti-windup). It stands in for the driver or robot that holds
// speed in the FMVSS 126 slowly increasing steer, ISO 4138, ISO 7401 and ISO 3888-1.
//
// ProfileDriver: the scenario's SteeringProfile as an open-loop steering robot, plus the speed
// holder. (Without a Driver the simulator evaluates the profile at the RK4 stage times; a Driver
// holds it over each step instead, a difference of one plant step.)
//
// PreviewDriver: a single-point preview lateral-offset path follower with a path-curvature
// feed-forward, a first-order steering lag and the speed holder (optionally coasting, zero drive
// torque, once the CG passes coast_from_x_m: ISO 3888-2's throttle release at the track entry).
// Each step, with the CG's foot point on the path (station s, signed lateral offset e_y positive
// to the right, path direction theta there):
//   chi    = psi + beta                     course angle (the direction the car is moving in)
//   e_chi  = chi - theta                    course error
//   L_p    = max(min_preview_m, vx * preview_time_s)
//   e_p    = e_y + L_p * sin(e_chi)         lateral offset, from the path's local tangent, of the
//                                           point L_p ahead along the course (the preview point)
//   kappa  = kappa_path(s + vx * feedforward_time_s)        curvature the path will ask for
//            - 2 * e_p / L_p^2              the arc through the preview point's correction
//            - k_h * e_chi / L_p            extra course damping
//   delta_target = (l + understeer_feedforward_rad_per_mps2 * vx^2) * kappa
//                  + k_r * (vx * kappa - r)                               road wheel, rad
//                  (the inner yaw-rate loop: the driver steers for the yaw rate the arc needs)
//   steer_target = i_s * delta_target (deg), clamped to +-max_steer_sw_deg
//   steer        = first-order lag of steer_target, time constant steer_lag_s (exact
//                  discretisation over each step): the driver's neuromuscular delay
// On a straight path the kinematic closed loop (no lags) has natural frequency sqrt(2) vx / L_p
// and damping ratio (2 + k_h) / (2 sqrt 2): 0.71 with k_h = 0, 1.06 with the default k_h = 1,
// margin that the steering lag and the car's yaw lag erode. kappa_path is the polyline's heading
// change over +-1 m of station; feedforward_time_s makes up for the lags. On a circle of radius R
// the feed-forward is right for a car whose steady-state steering is
// (l + understeer_feedforward_rad_per_mps2 * vx^2) / R; the steady offset that remains supplies
// the difference, about (kappa_needed - kappa_path) * L_p^2 / 2 (default feed-forward: Ackermann
// only, so 0.31 m inside the circle for the uncontrolled, oversteering paper car on R = 100 m at
// 60 km/h; below 0.05 m when the feed-forward is given the car's ISO 4138 gradient;
// tests/validation/driver_model_test states the bounds).
#pragma once

#include <vector>

#include "sim/maneuver.h"
#include "sim/simulator.h"

namespace yawlab {

struct SpeedHolderConfig {
  double kp_Nm_per_mps = 100.0;  // per wheel: about a 1 s speed time constant for the paper car
  double ki_Nm_per_m = 50.0;
  double max_torque_Nm = 600.0;   // per wheel
  double min_torque_Nm = -200.0;  // per wheel (engine braking)
};

class SpeedHolder {
 public:
  explicit SpeedHolder(const SpeedHolderConfig& config = {}) : config_(config) {}
  // Starts holding `target_mps` for `vehicle` (the feed-forward uses its drag and wheel radius).
  void Reset(const VehicleParamsd& vehicle, double target_mps);
  // Drive torque per wheel for the measured speed, after `dt_s` since the previous call.
  double TorqueNm(double vx_mps, double dt_s);
  double target_mps() const { return target_mps_; }

 private:
  SpeedHolderConfig config_;
  double target_mps_ = 0.0;
  double feedforward_Nm_ = 0.0;
  double integral_m_ = 0.0;
};

// What the path drivers share, between their steering target and the car: the steering wheel
// follows the target through a first-order lag (steer_lag_s, exact over each step: the driver's
// neuromuscular delay), and the drive torque is the speed holder's (holding the scenario's initial
// speed), or zero when not holding speed or once the CG's ground X reaches coast_from_x_m.
class SteerAndSpeed {
 public:
  SteerAndSpeed(double steer_lag_s, bool hold_speed, double coast_from_x_m,
                const SpeedHolderConfig& speed)
      : steer_lag_s_(steer_lag_s),
        hold_speed_(hold_speed),
        coast_from_x_m_(coast_from_x_m),
        speed_(speed) {}
  void Reset(const Scenario& scenario);
  // The command for `target_sw_deg` in state x at time t_s (the lag and the speed holder advance
  // by the time since the previous call).
  DriverCommand Command(double target_sw_deg, double t_s, const Stated& x);
  double steer_sw_deg() const { return steer_sw_deg_; }  // the lagged steering wheel

 private:
  double steer_lag_s_;
  bool hold_speed_;
  double coast_from_x_m_;
  SpeedHolder speed_;
  double steer_sw_deg_ = 0.0;
  double last_t_s_ = 0.0;
};

// The scenario's steering profile (open loop) with the speed held at the scenario's initial speed.
class ProfileDriver final : public Driver {
 public:
  explicit ProfileDriver(const SpeedHolderConfig& speed = {}) : speed_(speed) {}
  void Reset(const Scenario& scenario) override;
  DriverCommand Command(double t_s, const Stated& x) override;

 private:
  SteeringProfile profile_;
  SpeedHolder speed_;
  double last_t_s_ = 0.0;
};

// A path in the ground plane: a polyline through (x_m, y_m) (SAE ground axes: y to the right of
// the initial heading), extended along its first and last segments beyond its ends.
class Path {
 public:
  Path() = default;
  // Needs at least two points and no zero-length segment; throws std::invalid_argument otherwise.
  Path(std::vector<double> x_m, std::vector<double> y_m);

  struct Projection {
    double station_m = 0.0;  // arc length to the foot point (negative before the start)
    double offset_m = 0.0;   // signed distance: positive to the right of the path direction
    int segment = 0;         // the segment of the foot point (a hint for the next call)
  };
  // The nearest point of the path to (x_m, y_m). `hint` (a previous Projection::segment, or -1
  // for none) restricts the search to a window around it, widened to the whole path when the
  // nearest point lies on the window's edge.
  Projection Project(double x_m, double y_m, int hint = -1) const;

  // Direction of segment `segment` (rad, from the x axis toward y).
  double HeadingAt(int segment) const;
  // Direction of the segment holding `station_m` (the end segments beyond the ends).
  double HeadingAtStation(double station_m) const;
  // Curvature at `station_m`: the heading change over [s - 1 m, s + 1 m] per metre (positive
  // turning right); 0 beyond the ends.
  double CurvatureAt(double station_m) const;
  const std::vector<double>& x_m() const { return x_m_; }
  const std::vector<double>& y_m() const { return y_m_; }
  double length_m() const { return station_m_.empty() ? 0.0 : station_m_.back(); }

 private:
  // Projection onto segment i (the first and last segments extend to infinity outward).
  Projection OnSegment(int i, double x_m, double y_m, double* distance_sq) const;
  std::vector<double> x_m_, y_m_, station_m_;
};

struct PreviewDriverConfig {
  double preview_time_s = 1.2;
  double min_preview_m = 5.0;
  double steer_lag_s = 0.1;
  double heading_gain = 1.0;          // k_h: course-error damping
  double feedforward_time_s = 0.3;    // look-ahead of the curvature feed-forward
  bool curvature_feedforward = true;  // false: feedback only
  double yaw_rate_gain_s = 0.1;       // k_r: road-wheel rad per rad/s of yaw-rate error
  double understeer_feedforward_rad_per_mps2 = 0.0;  // 0: geometric (Ackermann) feed-forward only
  double max_steer_sw_deg = 720.0;
  bool hold_speed = true;        // false: zero drive torque from the start
  double coast_from_x_m = 1e30;  // zero drive torque once the CG's ground X reaches this
  SpeedHolderConfig speed;
};

class PreviewDriver final : public Driver {
 public:
  PreviewDriver(Path path, const PreviewDriverConfig& config = {});
  void Reset(const Scenario& scenario) override;
  DriverCommand Command(double t_s, const Stated& x) override;

  const Path& path() const { return path_; }
  // The CG's signed lateral offset from the path at the last command (positive right).
  double last_cg_offset_m() const { return cg_offset_m_; }
  const PreviewDriverConfig& config() const { return config_; }

 private:
  Path path_;
  PreviewDriverConfig config_;
  SteerAndSpeed output_;
  double wheelbase_m_ = 2.42;
  double steering_ratio_ = 20.0;
  int hint_ = -1;
  double cg_offset_m_ = 0.0;
};

}  // namespace yawlab
