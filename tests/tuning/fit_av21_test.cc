// The AV-21 worked example (docs/fit.md): yawlab fit on the two shipped windows of a real race-car
// log (data/traces/av21/, GPL-3.0), against a peer run in the same test: a linear bicycle model
// with separate front and rear axle stiffness and the yaw inertia, fitted by Ceres to the same
// yaw rate (single shooting, the measured speed and road-wheel angle as inputs, the measured vy
// and yaw rate as the initial state). Issue #10's acceptance: yawlab's yaw-rate NRMSE is no worse
// than the peer's on each window, with a plausible yaw inertia (here held at 1000 kg*m^2: the data
// do not determine it, docs/fit.md). The fit's speed is timed by bench/fit_bench.cc (BM_FitAv21).
#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/io/vehicle_io.h"
#include "tests/tuning/av21_fit_options.h"
#include "tuning/fit.h"

namespace yawlab {
namespace {

const std::string kDataDir = YAWLAB_DATA_DIR;
const char* const kWindows[] = {"putnam_30_90s", "putnam_300_360s"};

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
};

PeerFit FitPeer(const FitTrace& f, const VehicleParamsd& p) {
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
  return {theta[0] * 1e5, theta[1] * 1e5, theta[2] * 1e3, std::sqrt(sse / n) / (hi - lo)};
}

// The fit frees the axles' stiffnesses and the steering delay, with the friction of racing slicks
// (Av21FitOptions) and Iz held at the vehicle file's 1000 kg*m^2.
TEST(Av21, YawlabFitIsNoWorseThanTheLinearBicyclePeerOnEachWindow) {
  const VehicleParamsd start = LoadVehicle(kDataDir + "/vehicles/av21.json");
  for (const char* window : kWindows) {
    const FitTrace trace = LoadFitTrace(kDataDir + "/traces/av21/" + window + ".csv");
    const PeerFit peer = FitPeer(trace, start);
    const FitResult r = FitVehicle({trace}, start, Av21FitOptions());
    ASSERT_TRUE(r.ok) << window;
    double nrmse = NAN;
    for (const FitChannelReport& c : r.channels) {
      if (c.channel == FitChannel::kYawRate) nrmse = c.after.nrmse;
    }
    std::printf(
        "%s: yawlab NRMSE %.5f; peer NRMSE %.5f (Cf %.0f, Cr %.0f N/rad per axle, Iz %.0f)\n",
        window, nrmse, peer.nrmse, peer.cf_axle, peer.cr_axle, peer.iz);
    // No tolerance: the same yaw-rate samples, the same measure.
    EXPECT_LE(nrmse, peer.nrmse) << window;
    EXPECT_TRUE(r.gate_passed) << window << ": " << r.gate_failures.front();
    EXPECT_DOUBLE_EQ(r.vehicle.yaw_inertia_kgm2, start.yaw_inertia_kgm2) << window;
  }
}

}  // namespace
}  // namespace yawlab
