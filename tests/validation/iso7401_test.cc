// ISO 7401 and ISO 4138 (validation/iso7401.h): the step-response figures on first- and
// second-order systems with known answers, the understeer gradient of a synthetic linear car, and
// the step steer of the simulated car at its target lateral acceleration.
#include "validation/iso7401.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A steering ramp from t_s over rise_s (rise_s -> 0: a step) into a first-order lag of gain K:
//   ramp:  y = K/T * ((t - t_s) - tau * (1 - exp(-(t - t_s)/tau)))           t_s <= t <= t_s + T
//   after: y = K * (1 - tau/T * (exp(T/tau) - 1) * exp(-(t - t_s)/tau))
// t0 (50 % of the input) = t_s + T/2; y reaches 90 % at t_s + tau * ln(10 tau/T (exp(T/tau) - 1))
// when that is after the ramp, so the response time is tau ln(10 tau (e^(T/tau) - 1) / T) - T/2,
// which tends to tau ln 10 for a step.
struct FirstOrder {
  std::vector<double> t, u, y;
};
FirstOrder FirstOrderRun(double tau, double rise, double gain, double dt) {
  FirstOrder r;
  const double ts = 1.0;
  for (double t = 0.0; t <= 8.0 + 1e-12; t += dt) {
    const double s = t - ts;
    double u = 0.0, y = 0.0;
    if (s > 0.0 && s <= rise) {
      u = s / rise;
      y = gain / rise * (s - tau * (1.0 - std::exp(-s / tau)));
    } else if (s > rise) {
      u = 1.0;
      y = gain * (1.0 - tau / rise * (std::exp(rise / tau) - 1.0) * std::exp(-s / tau));
    }
    r.t.push_back(t);
    r.u.push_back(u);
    r.y.push_back(y);
  }
  return r;
}

TEST(StepResponse, FirstOrderLagResponseTimeIsTauLnTenForAStep) {
  for (double tau : {0.1, 0.15, 0.3}) {
    const double rise = 0.002;
    const FirstOrder r = FirstOrderRun(tau, rise, 2.5, 0.0005);
    const StepResponseMetrics m = ComputeStepResponse(r.t, r.u, r.y, 7.0, 8.0);
    ASSERT_TRUE(m.ok) << m.error;
    EXPECT_NEAR(m.t0_s, 1.0 + rise / 2.0, 1e-9);
    const double exact =
        tau * std::log(10.0 * tau / rise * (std::exp(rise / tau) - 1.0)) - rise / 2.0;
    EXPECT_NEAR(m.response_time_s, exact, 2e-5) << tau;
    EXPECT_NEAR(m.response_time_s, tau * std::log(10.0), 2e-3) << tau;  // the step limit
    EXPECT_NEAR(m.gain, 2.5, 1e-6);
    EXPECT_TRUE(std::isnan(m.peak_time_s));  // no overshoot, no peak
    EXPECT_DOUBLE_EQ(m.overshoot, 0.0);
  }
}

TEST(StepResponse, FirstOrderLagBehindASteeringRamp) {
  const double tau = 0.2, rise = 0.1;
  const FirstOrder r = FirstOrderRun(tau, rise, -1.2, 0.001);  // a negative gain works as well
  const StepResponseMetrics m = ComputeStepResponse(r.t, r.u, r.y, 7.0, 8.0);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.t0_s, 1.05, 1e-9);
  // 0.2 ln(10 * 2 (e^0.5 - 1)) - 0.05 = 0.2 ln(12.974) - 0.05 = 0.46261 s.
  EXPECT_NEAR(m.response_time_s, 0.2 * std::log(20.0 * (std::exp(0.5) - 1.0)) - 0.05, 1e-5);
  EXPECT_NEAR(m.response_time_s, 0.46261, 1e-4);
  EXPECT_NEAR(m.gain, -1.2, 1e-6);
}

// Second order, zeta = 0.4, omega_n = 12 rad/s, behind a 2 ms ramp: overshoot
// exp(-pi zeta / sqrt(1 - zeta^2)) = 25.38 %, peak time pi / omega_d = 0.28566 s.
TEST(StepResponse, SecondOrderOvershootAndPeakTime) {
  const double zeta = 0.4, wn = 12.0, wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double dt = 0.0002, rise = 0.002;
  std::vector<double> t, u, y;
  // Integrate y'' = wn^2 (u - y) - 2 zeta wn y' exactly enough with small steps (RK4).
  double pos = 0.0, vel = 0.0;
  const auto input = [&](double ti) { return std::clamp((ti - 1.0) / rise, 0.0, 1.0); };
  for (double ti = 0.0; ti <= 6.0 + 1e-12; ti += dt) {
    t.push_back(ti);
    u.push_back(input(ti));
    y.push_back(pos);
    const auto f = [&](double tt, double p, double v, double* dp, double* dv) {
      *dp = v;
      *dv = wn * wn * (input(tt) - p) - 2.0 * zeta * wn * v;
    };
    double k1p, k1v, k2p, k2v, k3p, k3v, k4p, k4v;
    f(ti, pos, vel, &k1p, &k1v);
    f(ti + dt / 2, pos + dt / 2 * k1p, vel + dt / 2 * k1v, &k2p, &k2v);
    f(ti + dt / 2, pos + dt / 2 * k2p, vel + dt / 2 * k2v, &k3p, &k3v);
    f(ti + dt, pos + dt * k3p, vel + dt * k3v, &k4p, &k4v);
    pos += dt / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    vel += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  }
  const StepResponseMetrics m = ComputeStepResponse(t, u, y, 5.0, 6.0);
  ASSERT_TRUE(m.ok);
  EXPECT_NEAR(m.overshoot, std::exp(-kPi * zeta / std::sqrt(1.0 - zeta * zeta)), 2e-3);
  EXPECT_NEAR(m.overshoot, 0.2538, 2e-3);
  EXPECT_NEAR(m.peak_time_s, kPi / wd, 1e-3);
  EXPECT_NEAR(m.gain, 1.0, 1e-6);
  EXPECT_NEAR(m.steady_drift, 0.0, 1e-6);
}

// A linear car: delta_H = 40 deg/g * ay / g + 2 deg at 22 m/s, i_s = 16, l = 2.5 m:
// U = (40 / 16) - (2.5 / 22^2) * g * 180/pi = 2.5 - 2.9032 = -0.4032 deg/g.
TEST(Iso4138, UndersteerGradientOfALinearCar) {
  VehicleParamsd v;
  v.steering_ratio = 16.0;
  v.cg_to_front_axle_m = 1.2;
  v.cg_to_rear_axle_m = 1.3;
  v.gravity_mps2 = 9.81;
  Iso4138Config c;
  std::vector<TraceRow> trace;
  for (double t = 0.0; t < 30.0; t += 0.01) {
    TraceRow row{};
    row.t_s = t;
    row.vx_mps = 22.0;
    row.ay_mps2 = t > c.start_s ? 0.25 * (t - c.start_s) : 0.0;
    row.steer_sw_deg = 40.0 * row.ay_mps2 / 9.81 + (t > c.start_s ? 2.0 : 0.0);
    trace.push_back(row);
  }
  const Iso4138Result r = EvaluateSteadyStateRamp(trace, v, 1, c, 4.0);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_NEAR(r.steer_gradient_deg_per_g, 40.0, 1e-9);
  EXPECT_NEAR(r.ackermann_gradient_deg_per_g, 16.0 * 2.5 / (22.0 * 22.0) * 9.81 * 180.0 / kPi,
              1e-9);
  EXPECT_NEAR(r.understeer_gradient_deg_per_g, 2.5 - 2.5 / 484.0 * 9.81 * 180.0 / kPi, 1e-9);
  EXPECT_NEAR(r.understeer_gradient_deg_per_g, -0.4032, 1e-4);
  EXPECT_NEAR(r.steer_at_target_ay_deg, 40.0 * 4.0 / 9.81 + 2.0, 1e-6);
  EXPECT_NEAR(r.mean_speed_mps, 22.0, 1e-12);
}

TEST(Iso7401Run, StepSteerOfTheSimulatedCarReachesItsTargetAy) {
  const Scenario base =
      LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
  const ControllerSpec spec =
      LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_paper_tuned.json");
  Iso7401Config c;
  const Iso7401Result r = RunStepSteerAtTargetAy(base, spec, 20.0, c, false);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  ASSERT_TRUE(r.yaw_rate.ok) << r.yaw_rate.error;
  EXPECT_NEAR(r.ay.steady_value, 4.0, c.ay_tolerance_mps2);
  EXPECT_NEAR(r.steady_speed_kmh, 80.0, 2.5);
  // The yaw rate follows the steer within a few hundred milliseconds and ay lags the yaw rate.
  EXPECT_GT(r.yaw_rate.response_time_s, 0.03);
  EXPECT_LT(r.yaw_rate.response_time_s, 0.5);
  EXPECT_GT(r.ay.response_time_s, r.yaw_rate.response_time_s);
  // Steady state: yaw rate = ay / v (deg/s), within 3 %.
  EXPECT_NEAR(r.yaw_rate.steady_value, r.ay.steady_value / (80.0 / 3.6) * 180.0 / kPi,
              0.03 * r.yaw_rate.steady_value);
}

}  // namespace
}  // namespace yawlab
