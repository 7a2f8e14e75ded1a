#include "validation/driver_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "model/units.h"

namespace yawlab {
namespace {
// Segments searched around the hint: 40 back, 160 ahead (10 m and 40 m at 0.25 m spacing).
constexpr int kWindowBack = 40;
constexpr int kWindowAhead = 160;
}  // namespace

void SpeedHolder::Reset(const VehicleParamsd& vehicle, double target_mps) {
  target_mps_ = target_mps;
  const double drag_N = 0.5 * vehicle.air_density_kg_per_m3 * vehicle.drag_coefficient *
                        vehicle.frontal_area_m2 * target_mps * target_mps;
  feedforward_Nm_ = drag_N * vehicle.wheel_radius_m / kNumWheels;
  integral_m_ = 0.0;
}

double SpeedHolder::TorqueNm(double vx_mps, double dt_s) {
  const double error_mps = target_mps_ - vx_mps;
  const double unclamped = feedforward_Nm_ + config_.kp_Nm_per_mps * error_mps +
                           config_.ki_Nm_per_m * (integral_m_ + error_mps * dt_s);
  const double torque = std::clamp(unclamped, config_.min_torque_Nm, config_.max_torque_Nm);
  // Anti-windup: integrate only while the output is not held at a limit (or moving off it).
  if (torque == unclamped) integral_m_ += error_mps * dt_s;
  return torque;
}

void SteerAndSpeed::Reset(const Scenario& scenario) {
  speed_.Reset(scenario.vehicle, scenario.initial_speed_mps);
  steer_sw_deg_ = 0.0;
  last_t_s_ = 0.0;
}

DriverCommand SteerAndSpeed::Command(double target_sw_deg, double t_s, const Stated& x) {
  const double dt_s = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = t_s;
  const double blend = steer_lag_s_ > 0.0 ? 1.0 - std::exp(-dt_s / steer_lag_s_) : 1.0;
  steer_sw_deg_ += blend * (target_sw_deg - steer_sw_deg_);
  DriverCommand command;
  command.steer_sw_deg = steer_sw_deg_;
  const bool coasting = !hold_speed_ || x[kX] >= coast_from_x_m_;
  const double torque = speed_.TorqueNm(x[kVx], dt_s);
  command.drive_torque_Nm = coasting ? 0.0 : torque;
  return command;
}

void ProfileDriver::Reset(const Scenario& scenario) {
  profile_ = scenario.steering;
  speed_.Reset(scenario.vehicle, scenario.initial_speed_mps);
  last_t_s_ = 0.0;
}

DriverCommand ProfileDriver::Command(double t_s, const Stated& x) {
  const double dt = std::max(0.0, t_s - last_t_s_);
  last_t_s_ = t_s;
  DriverCommand command;
  command.steer_sw_deg = profile_.SteerSwDeg(t_s);
  command.drive_torque_Nm = speed_.TorqueNm(x[kVx], dt);
  return command;
}

Path::Path(std::vector<double> x_m, std::vector<double> y_m)
    : x_m_(std::move(x_m)), y_m_(std::move(y_m)) {
  if (x_m_.size() != y_m_.size() || x_m_.size() < 2) {
    throw std::invalid_argument("a path needs at least two points, as many x as y");
  }
  station_m_.assign(x_m_.size(), 0.0);
  for (size_t i = 1; i < x_m_.size(); ++i) {
    const double length = std::hypot(x_m_[i] - x_m_[i - 1], y_m_[i] - y_m_[i - 1]);
    if (!(length > 0.0)) throw std::invalid_argument("a path has a zero-length segment");
    station_m_[i] = station_m_[i - 1] + length;
  }
}

Path::Projection Path::OnSegment(int i, double x_m, double y_m, double* distance_sq) const {
  const double x0 = x_m_[i], y0 = y_m_[i];
  const double length = station_m_[i + 1] - station_m_[i];
  const double ux = (x_m_[i + 1] - x0) / length, uy = (y_m_[i + 1] - y0) / length;
  const double wx = x_m - x0, wy = y_m - y0;
  double along = wx * ux + wy * uy;
  const int last = static_cast<int>(x_m_.size()) - 2;
  if (i > 0) along = std::max(along, 0.0);        // the first segment extends backwards
  if (i < last) along = std::min(along, length);  // the last segment extends forwards
  const double px = x0 + along * ux, py = y0 + along * uy;
  *distance_sq = (x_m - px) * (x_m - px) + (y_m - py) * (y_m - py);
  Projection p;
  p.station_m = station_m_[i] + along;
  // Cross product of the direction with the offset vector: positive when the point lies to the
  // right (SAE ground axes, y to the right of x).
  p.offset_m = ux * (y_m - py) - uy * (x_m - px);
  if (std::abs(p.offset_m) < std::sqrt(*distance_sq) - 1e-9) {
    // Foot point at a vertex: the signed distance keeps the side of the segment's own line.
    const double side = ux * wy - uy * wx;
    p.offset_m = std::copysign(std::sqrt(*distance_sq), side);
  }
  p.segment = i;
  return p;
}

Path::Projection Path::Project(double x_m, double y_m, int hint) const {
  const int n_segments = static_cast<int>(x_m_.size()) - 1;
  int lo = 0, hi = n_segments - 1;
  if (hint >= 0) {
    lo = std::max(0, hint - kWindowBack);
    hi = std::min(n_segments - 1, hint + kWindowAhead);
  }
  Projection best;
  double best_d2 = INFINITY;
  for (int i = lo; i <= hi; ++i) {
    double d2;
    const Projection p = OnSegment(i, x_m, y_m, &d2);
    if (d2 < best_d2) {
      best_d2 = d2;
      best = p;
    }
  }
  const bool on_edge =
      (best.segment == lo && lo > 0) || (best.segment == hi && hi < n_segments - 1);
  if (hint >= 0 && on_edge) return Project(x_m, y_m, -1);
  return best;
}

double Path::HeadingAt(int segment) const {
  const int i = std::clamp(segment, 0, static_cast<int>(x_m_.size()) - 2);
  return std::atan2(y_m_[i + 1] - y_m_[i], x_m_[i + 1] - x_m_[i]);
}

double Path::HeadingAtStation(double station_m) const {
  const auto it = std::upper_bound(station_m_.begin(), station_m_.end(), station_m);
  return HeadingAt(static_cast<int>(it - station_m_.begin()) - 1);
}

double Path::CurvatureAt(double station_m) const {
  constexpr double kHalfWindow_m = 1.0;
  const double from = std::max(station_m - kHalfWindow_m, 0.0);
  const double to = std::min(station_m + kHalfWindow_m, length_m());
  if (!(to > from)) return 0.0;
  return std::remainder(HeadingAtStation(to) - HeadingAtStation(from), 2.0 * kPi) / (to - from);
}

PreviewDriver::PreviewDriver(Path path, const PreviewDriverConfig& config)
    : path_(std::move(path)),
      config_(config),
      output_(config.steer_lag_s, config.hold_speed, config.coast_from_x_m, config.speed) {}

void PreviewDriver::Reset(const Scenario& scenario) {
  wheelbase_m_ = scenario.vehicle.wheelbase_m();
  steering_ratio_ = scenario.vehicle.steering_ratio;
  output_.Reset(scenario);
  hint_ = -1;
  cg_offset_m_ = 0.0;
}

DriverCommand PreviewDriver::Command(double t_s, const Stated& x) {
  const double vx = x[kVx];
  const double course = x[kPsi] + std::atan2(x[kVy], vx);
  const double preview_m = std::max(config_.min_preview_m, vx * config_.preview_time_s);
  const Path::Projection cg = path_.Project(x[kX], x[kY], hint_);
  hint_ = cg.segment;
  cg_offset_m_ = cg.offset_m;
  const double course_error_rad = std::remainder(course - path_.HeadingAt(cg.segment), 2.0 * kPi);
  const double preview_offset_m = cg.offset_m + preview_m * std::sin(course_error_rad);
  const double feedforward_per_m =
      config_.curvature_feedforward
          ? path_.CurvatureAt(cg.station_m + vx * config_.feedforward_time_s)
          : 0.0;
  const double curvature_per_m = feedforward_per_m -
                                 2.0 * preview_offset_m / (preview_m * preview_m) -
                                 config_.heading_gain * course_error_rad / preview_m;
  const double delta_rad =
      (wheelbase_m_ + config_.understeer_feedforward_rad_per_mps2 * vx * vx) * curvature_per_m +
      config_.yaw_rate_gain_s * (vx * curvature_per_m - x[kR]);
  const double target_deg = std::clamp(delta_rad * steering_ratio_ * kRadToDeg,
                                       -config_.max_steer_sw_deg, config_.max_steer_sw_deg);
  return output_.Command(target_deg, t_s, x);
}

}  // namespace yawlab
