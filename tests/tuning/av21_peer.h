// The peer of the AV-21 worked example (docs/fit.md), shared by tests/tuning/fit_av21_test.cc:
// a linear bicycle model with separate front and rear axle stiffness and the yaw inertia, fitted
// by Ceres to the same yaw rate (single shooting, the measured speed and road-wheel angle as
// inputs, the measured vy and yaw rate as the initial state). Also PieceOf, which cuts a piece of
// rows out of a trace (time re-based), for the pieces of the shipped windows the fit is tried on.
#pragma once

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tuning/fit.h"

namespace yawlab {

// The peer: x = (vy, r); inputs vx(t), delta(t) linear between rows; RK4, two steps per row.
struct BicycleYawRate {
  const FitTrace* f;
  double m, a, b;
  template <class T>
  bool operator()(const T* const theta, T* residuals) const {
    const T cf = theta[0] * 1e5, cr = theta[1] * 1e5, iz = theta[2] * 1e3;
    const std::vector<double>& r_meas = f->measured[static_cast<int>(FitChannel::kYawRate)];
    T vy = T(f->vy_mps[0]), r = T(r_meas[0]);
    const auto rhs = [&](double vx, double delta, const T& y, const T& w, T* dy, T* dw) {
      const T fyf = cf * (T(delta) - (y + T(a) * w) / T(vx));
      const T fyr = cr * (-(y - T(b) * w) / T(vx));
      *dy = (fyf + fyr) / T(m) - T(vx) * w;
      *dw = (T(a) * fyf - T(b) * fyr) / iz;
    };
    const size_t n = f->t_s.size();
    for (size_t k = 0; k < n; ++k) {
      using std::isfinite;
      if (!isfinite(r)) return false;  // a diverging trial step: rejected, not logged
      residuals[k] = r - T(r_meas[k]);
      if (k + 1 == n) break;
      const double dt = f->t_s[k + 1] - f->t_s[k];
      for (int j = 0; j < 2; ++j) {
        const auto at = [&](double s, const std::vector<double>& v) {
          return v[k] + s * (v[k + 1] - v[k]);  // s: a share of the row interval
        };
        const double s0 = j * 0.5, s1 = s0 + 0.25, s2 = s0 + 0.5;
        const double h = 0.5 * dt;
        T k1y, k1r, k2y, k2r, k3y, k3r, k4y, k4r;
        rhs(at(s0, f->vx_mps), at(s0, f->steer), vy, r, &k1y, &k1r);
        rhs(at(s1, f->vx_mps), at(s1, f->steer), vy + T(0.5 * h) * k1y, r + T(0.5 * h) * k1r, &k2y,
            &k2r);
        rhs(at(s1, f->vx_mps), at(s1, f->steer), vy + T(0.5 * h) * k2y, r + T(0.5 * h) * k2r, &k3y,
            &k3r);
        rhs(at(s2, f->vx_mps), at(s2, f->steer), vy + T(h) * k3y, r + T(h) * k3r, &k4y, &k4r);
        vy += T(h / 6.0) * (k1y + T(2.0) * k2y + T(2.0) * k3y + k4y);
        r += T(h / 6.0) * (k1r + T(2.0) * k2r + T(2.0) * k3r + k4r);
      }
    }
    return true;
  }
};

struct PeerFit {
  double cf_axle, cr_axle, iz, nrmse;
  std::vector<double> residuals;  // simulated minus measured yaw rate (rad/s), per row
};

inline PeerFit FitPeer(const FitTrace& f, const VehicleParamsd& p) {
  double theta[3] = {1.2, 1.2, 1.0};  // 120000 N/rad per axle, 1000 kg*m^2
  const int n = static_cast<int>(f.t_s.size());
  ceres::Problem problem;
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<BicycleYawRate, ceres::DYNAMIC, 3>(
          new BicycleYawRate{&f, p.mass_kg, p.cg_to_front_axle_m, p.cg_to_rear_axle_m}, n),
      nullptr, theta);
  for (int j = 0; j < 3; ++j) problem.SetParameterLowerBound(theta, j, 0.01);
  ceres::Solver::Options so;
  so.max_num_iterations = 100;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  std::vector<double> res(n);
  BicycleYawRate{&f, p.mass_kg, p.cg_to_front_axle_m, p.cg_to_rear_axle_m}(theta, res.data());
  const std::vector<double>& r = f.measured[static_cast<int>(FitChannel::kYawRate)];
  double sse = 0, lo = r[0], hi = r[0];
  for (int k = 0; k < n; ++k) {
    sse += res[k] * res[k];
    lo = std::min(lo, r[k]);
    hi = std::max(hi, r[k]);
  }
  return {theta[0] * 1e5, theta[1] * 1e5, theta[2] * 1e3, std::sqrt(sse / n) / (hi - lo), res};
}

// Rows [first, first + count) of `f`, time re-based to start at `f`'s first time.
inline FitTrace PieceOf(const FitTrace& f, size_t first, size_t count) {
  const auto cut = [&](std::vector<double>& v) {
    if (!v.empty()) v = std::vector<double>(v.begin() + first, v.begin() + first + count);
  };
  FitTrace p = f;
  cut(p.t_s);
  for (double& t : p.t_s) t += f.t_s.front() - f.t_s[first];
  cut(p.steer);
  cut(p.vx_mps);
  cut(p.vy_mps);
  cut(p.mu);
  for (std::vector<double>& v : p.brake_Nm) cut(v);
  for (std::vector<double>& v : p.measured) cut(v);
  return p;
}

}  // namespace yawlab
