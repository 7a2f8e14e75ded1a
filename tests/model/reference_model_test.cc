// The 2-DOF reference (model/reference_model.h): eqs. 20-24, saturation, filter, derivatives.
#include "model/reference_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

TEST(ReferenceModel, UnsaturatedTargetsFollowEquations20To22) {
  const VehicleParamsd p;
  const ReferenceModel ref(p, 0.05);
  const double vx = 20.0, delta = 0.01;
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m, l = a + b, m = p.mass_kg;
  const double c = p.front_cornering_stiffness_N_per_rad;
  const double k_us = m * (b * c - a * c) / (2 * l * c * c);
  const ReferenceOutput o = ref.Targets(delta, vx, 1.0);
  EXPECT_DOUBLE_EQ(o.yaw_rate_ss_radps, vx / (l + k_us * vx * vx) * delta);
  EXPECT_DOUBLE_EQ(o.beta_ss_rad,
                   (b - a / l * m / (2 * c) * vx * vx) / (l + k_us * vx * vx) * delta);
  // Table 1's car is nearly neutral (b > a by 14 mm): K_US is small and positive.
  EXPECT_GT(k_us, 0.0);
  EXPECT_LT(k_us, 2e-4);
}

TEST(ReferenceModel, TargetsSaturateAtTheAdhesionLimitsWithTheirSign) {
  const ReferenceModel ref(VehicleParamsd(), 0.05);
  const double vx = 22.2222, mu = 0.4, g = 9.81;
  const ReferenceOutput right = ref.Targets(0.1, vx, mu);
  EXPECT_DOUBLE_EQ(right.yaw_rate_target_radps, 0.85 * mu * g / vx);
  EXPECT_DOUBLE_EQ(right.beta_bound_rad, std::atan(0.02 * mu * g));
  EXPECT_LT(right.beta_ss_rad, 0.0);  // at 80 km/h the steady-state sideslip points left
  EXPECT_DOUBLE_EQ(right.beta_target_rad, -right.beta_bound_rad);
  const ReferenceOutput left = ref.Targets(-0.1, vx, mu);
  EXPECT_DOUBLE_EQ(left.yaw_rate_target_radps, -right.yaw_rate_target_radps);
}

TEST(ReferenceModel, FilterReachesSixtyThreePercentAfterOneTimeConstant) {
  ReferenceModel ref(VehicleParamsd(), 0.05);
  const double dt = 1e-3;
  ReferenceOutput o;
  for (int k = 0; k < 50; ++k) o = ref.Step(0.005, 20.0, 1.0, dt);
  o = ref.Step(0.005, 20.0, 1.0, dt);  // reports the state after 50 samples = one tau
  EXPECT_NEAR(o.yaw_rate_radps / o.yaw_rate_target_radps, 1.0 - std::exp(-1.0), 1e-9);
}

TEST(ReferenceModel, DerivativeIsAnalyticAndMatchesTheFilteredSignal) {
  ReferenceModel ref(VehicleParamsd(), 0.05);
  const double dt = 1e-4;
  ReferenceOutput prev = ref.Step(0.004, 20.0, 1.0, dt);
  ReferenceOutput next = ref.Step(0.004, 20.0, 1.0, dt);
  EXPECT_NEAR((next.yaw_rate_radps - prev.yaw_rate_radps) / dt,
              0.5 * (prev.yaw_rate_dot_radps2 + next.yaw_rate_dot_radps2),
              1e-6 * std::abs(prev.yaw_rate_dot_radps2));
}

// With the roll steer the reference is the car's own linear response: the 8-DOF nominal car (no
// plant mismatch) in a gentle steady turn at 80 km/h yaws as the reference says, within 3 %, while
// eq. 22 as printed (tire stiffnesses only) misses it by far, as the car's roll steer oversteers.
TEST(ReferenceModel, WithRollSteerItIsTheNominalCarsOwnSteadyYawGain) {
  Scenario s = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json");
  s.plant_factors.clear();
  s.friction.mu = 1.0;
  s.steering.amplitude_deg = 3.0;  // about 0.1 g: linear tires
  s.duration_s = 10.0;
  const SimulationResult r = Simulate(s, nullptr);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const TraceRow& end = r.trace.back();
  const double gain = end.yaw_rate_radps / end.delta_rw_rad;
  const ReferenceModel with(s.vehicle, 0.05, true), without(s.vehicle, 0.05, false);
  const double with_gain = with.Targets(1e-3, end.vx_mps, 1.0).yaw_rate_ss_radps / 1e-3;
  const double without_gain = without.Targets(1e-3, end.vx_mps, 1.0).yaw_rate_ss_radps / 1e-3;
  EXPECT_NEAR(with_gain / gain, 1.0, 0.03);
  EXPECT_GT(std::abs(without_gain / gain - 1.0), 0.2);
}

// With the bicycle dynamics the reference follows the nominal 8-DOF car through a quick steer
// (0.2 s ramp at 80 km/h, linear tires) to a few percent of its steady yaw rate, where the
// first-order lag of the steady state leads it by far more: the car's own yaw lag is no error.
TEST(ReferenceModel, WithBicycleDynamicsItFollowsTheNominalCarThroughATransient) {
  Scenario s = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json");
  s.plant_factors.clear();
  s.friction.mu = 1.0;
  s.steering.amplitude_deg = 3.0;
  s.steering.end_s = s.steering.start_s + 0.2;
  s.duration_s = 4.0;
  s.log_dt_s = s.dt_s;
  const SimulationResult r = Simulate(s, nullptr);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  ReferenceModel bicycle(s.vehicle, 0.05, true, true), lag(s.vehicle, 0.05, true, false);
  double worst_bicycle = 0.0, worst_lag = 0.0;
  for (const TraceRow& row : r.trace) {
    const double rb = bicycle.Step(row.delta_rw_rad, row.vx_mps, 1.0, s.dt_s).yaw_rate_radps;
    const double rl = lag.Step(row.delta_rw_rad, row.vx_mps, 1.0, s.dt_s).yaw_rate_radps;
    worst_bicycle = std::max(worst_bicycle, std::abs(rb - row.yaw_rate_radps));
    worst_lag = std::max(worst_lag, std::abs(rl - row.yaw_rate_radps));
  }
  const double steady = std::abs(r.trace.back().yaw_rate_radps);
  ASSERT_GT(steady, 0.02);
  EXPECT_LT(worst_bicycle, 0.05 * steady);
  EXPECT_GT(worst_lag, 3.0 * worst_bicycle);
}

// The bicycle reference saturates as eq. 23: a large steer at 80 km/h on mu = 0.4 is held at
// 0.85*mu*g/vx, and its derivative is zero there.
TEST(ReferenceModel, TheBicycleReferenceIsHeldAtTheAdhesionLimit) {
  const VehicleParamsd p;
  ReferenceModel bicycle(p, 0.05, false, true);
  ReferenceOutput out;
  for (int k = 0; k < 3000; ++k) out = bicycle.Step(0.07, 22.0, 0.4, 1e-3);
  EXPECT_NEAR(out.yaw_rate_radps, 0.85 * 0.4 * 9.81 / 22.0, 1e-9);
  EXPECT_EQ(out.yaw_rate_dot_radps2, 0.0);
  EXPECT_LE(std::abs(out.beta_rad), out.beta_bound_rad);
}

}  // namespace
}  // namespace yawlab
