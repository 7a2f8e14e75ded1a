#include "validation/lq_preview_driver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "model/units.h"

namespace yawlab {
namespace {
constexpr int kN = 5;  // [vy, r, y, psi, delta]
using Mat = Eigen::Matrix<double, kN, kN>;
using Vec = Eigen::Matrix<double, kN, 1>;

// The continuous model of the header (SAE: positive steer and yaw rate turn right), its slip angles
//   alpha_f = delta - vy / v - (a / v + K_rsf k_phi v) r,   alpha_r = -vy / v + (b / v - K_rsr
//   k_phi v) r
void ContinuousModel(const VehicleParamsd& p, double v, double tau, Mat* a, Vec* b) {
  const double cf = 2.0 * p.front_cornering_stiffness_N_per_rad;
  const double cr = 2.0 * p.rear_cornering_stiffness_N_per_rad;
  const double lf = p.cg_to_front_axle_m, lr = p.cg_to_rear_axle_m;
  const double m = p.mass_kg, iz = p.yaw_inertia_kgm2;
  const double roll_moment = p.sprung_mass_kg * p.roll_arm_m;
  const double k_phi =
      roll_moment / std::max(p.roll_stiffness_Nm_per_rad - roll_moment * p.gravity_mps2, 1.0);
  // Axle force = c * (vy coefficient * vy + r coefficient * r + delta coefficient * delta).
  const double front_r = -(lf / v + p.front_roll_steer_rad_per_rad * k_phi * v);
  const double rear_r = lr / v - p.rear_roll_steer_rad_per_rad * k_phi * v;
  a->setZero();
  b->setZero();
  (*a)(0, 0) = -(cf + cr) / (m * v);
  (*a)(0, 1) = (cf * front_r + cr * rear_r) / m - v;
  (*a)(0, 4) = cf / m;
  (*a)(1, 0) = (-lf * cf + lr * cr) / (iz * v);
  (*a)(1, 1) = (lf * cf * front_r - lr * cr * rear_r) / iz;
  (*a)(1, 4) = lf * cf / iz;
  (*a)(2, 0) = 1.0;
  (*a)(2, 3) = v;
  (*a)(3, 1) = 1.0;
  (*a)(4, 4) = -1.0 / tau;
  (*b)(4) = 1.0 / tau;
}
}  // namespace

LqPreviewGains DesignLqPreview(const VehicleParamsd& vehicle, double speed_mps,
                               const LqPreviewDriverConfig& config) {
  if (!(speed_mps > 0.0)) throw std::invalid_argument("an LQ preview design needs a speed > 0");
  const double t = config.sample_time_s;
  Mat ac;
  Vec bc;
  ContinuousModel(vehicle, speed_mps, std::max(config.steer_lag_s, 1e-3), &ac, &bc);
  Vec ec = Vec::Zero();  // the curvature's entry: e_psi' = r - v kappa
  ec(3) = -speed_mps;
  // Zero-order-hold discretisation: exp([[A, B, E], [0, 0, 0]] T) = [[Ad, Bd, Ed], [0, 1, 0], ...].
  Eigen::Matrix<double, kN + 2, kN + 2> augmented = Eigen::Matrix<double, kN + 2, kN + 2>::Zero();
  augmented.topLeftCorner<kN, kN>() = ac * t;
  augmented.block<kN, 1>(0, kN) = bc * t;
  augmented.block<kN, 1>(0, kN + 1) = ec * t;
  const Eigen::Matrix<double, kN + 2, kN + 2> phi = augmented.exp();
  const Mat a = phi.topLeftCorner<kN, kN>();
  const Vec b = phi.block<kN, 1>(0, kN);
  const Vec e = phi.block<kN, 1>(0, kN + 1);
  // Stage cost z'Qz: the offset, and the course error e_psi + vy / v weighted (v t_h)^2.
  Vec offset = Vec::Zero(), course = Vec::Zero();
  offset(2) = 1.0;
  course(3) = 1.0;
  course(0) = 1.0 / speed_mps;
  const Mat q = offset * offset.transpose() +
                std::pow(speed_mps * config.heading_time_s, 2) * course * course.transpose();
  const double r = config.steer_weight_per_rad2;

  // The discrete Riccati equation P = A'PA - A'PB (R + B'PB)^-1 B'PA + Q, by the structured
  // doubling algorithm (quadratic convergence, also where the open-loop car is unstable, beyond
  // an oversteering car's critical speed): A_k+1 = A_k (I + G_k H_k)^-1 A_k,
  // G_k+1 = G_k + A_k (I + G_k H_k)^-1 G_k A_k', H_k+1 = H_k + A_k' H_k (I + G_k H_k)^-1 A_k,
  // from A_0 = A, G_0 = B R^-1 B', H_0 = Q; H_k tends to P.
  Mat ak = a, gk = b * b.transpose() / r, p = q;
  bool converged = false;
  for (int iteration = 0; iteration < 100 && !converged; ++iteration) {
    const Eigen::PartialPivLU<Mat> lu(Mat::Identity() + gk * p);
    const Mat w = lu.solve(ak);  // (I + G H)^-1 A
    const Mat v = lu.solve(gk);  // (I + G H)^-1 G
    const Mat next_p = p + ak.transpose() * p * w;
    gk = gk + ak * v * ak.transpose();
    ak = ak * w;
    const double change = (next_p - p).norm();
    p = 0.5 * (next_p + next_p.transpose());
    converged = change <= 1e-12 * std::max(1.0, p.norm());
  }
  if (!converged || !p.allFinite()) {
    throw std::runtime_error("the LQ preview driver's Riccati equation did not converge at " +
                             std::to_string(speed_mps) + " m/s");
  }
  const double s = r + b.dot(p * b);
  const Eigen::Matrix<double, 1, kN> k = (b.transpose() * p * a) / s;
  const Mat closed = a - b * k;

  LqPreviewGains gains;
  gains.speed_mps = speed_mps;
  gains.feedback.assign(k.data(), k.data() + kN);
  const int n = std::max(1, static_cast<int>(std::lround(config.preview_time_s / t)));
  Vec w = p * e;  // (A - BK)'^j P E
  for (int j = 0; j < n; ++j) {
    gains.preview.push_back(b.dot(w) / s);
    w = closed.transpose() * w;
  }
  return gains;
}

LqPreviewDriver::LqPreviewDriver(Path path, const LqPreviewDriverConfig& config)
    : path_(std::move(path)),
      config_(config),
      output_(config.steer_lag_s, config.hold_speed, config.coast_from_x_m, config.speed) {}

void LqPreviewDriver::Reset(const Scenario& scenario) {
  vehicle_ = scenario.vehicle;
  output_.Reset(scenario);
  gains_ = DesignLqPreview(vehicle_, std::max(scenario.initial_speed_mps, 1.0), config_);
  target_sw_deg_ = 0.0;
  next_sample_t_s_ = 0.0;
  hint_ = -1;
  cg_offset_m_ = 0.0;
}

DriverCommand LqPreviewDriver::Command(double t_s, const Stated& x) {
  const double vx = x[kVx];
  const double ratio = vehicle_.steering_ratio;
  if (t_s >= next_sample_t_s_ - 1e-12) {
    next_sample_t_s_ += config_.sample_time_s;
    const double v = std::max(vx, 1.0);
    if (std::abs(v - gains_.speed_mps) > config_.redesign_speed_step_mps) {
      gains_ = DesignLqPreview(vehicle_, v, config_);
    }
    const Path::Projection cg = path_.Project(x[kX], x[kY], hint_);
    hint_ = cg.segment;
    cg_offset_m_ = cg.offset_m;
    const double heading_error = std::remainder(x[kPsi] - path_.HeadingAt(cg.segment), 2.0 * kPi);
    const double z[kN] = {x[kVy], x[kR], cg.offset_m, heading_error,
                          output_.steer_sw_deg() * kDegToRad / ratio};
    double u = 0.0;
    for (int i = 0; i < kN; ++i) u -= gains_.feedback[i] * z[i];
    const double step_m = v * config_.sample_time_s;
    for (size_t j = 0; j < gains_.preview.size(); ++j) {
      u -= gains_.preview[j] * path_.CurvatureAt(cg.station_m + step_m * static_cast<double>(j));
    }
    target_sw_deg_ =
        std::clamp(u * ratio * kRadToDeg, -config_.max_steer_sw_deg, config_.max_steer_sw_deg);
  }
  return output_.Command(target_sw_deg_, t_s, x);
}

}  // namespace yawlab
