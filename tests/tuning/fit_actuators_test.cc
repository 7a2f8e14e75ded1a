// The fit on the issue #10 model extensions: the steering actuator (transport delay and first-order
// lag, in the model for simulate and fit alike) and, in prescribed-speed mode, the drive and brake
// torques the measured speed implies (tuning/fit_inputs.h). Synthetic logs made by yawlab itself,
// with the truth known.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "model/dynamics.h"
#include "model/io/vehicle_io.h"
#include "model/units.h"
#include "sim/simulator.h"
#include "tests/tuning/fit_truth_scenario.h"
#include "tuning/fit.h"
#include "tuning/fit_inputs.h"

namespace yawlab {
namespace {

const std::string kDataDir = YAWLAB_DATA_DIR;

VehicleParamsd PaperSedan() { return LoadVehicle(kDataDir + "/vehicles/paper_sedan.json"); }

// The throttle log: 30 s, drive_torque_Nm 60 on every wheel, a chirp steer of 95 deg
// from 0.2 to 1.5 Hz from 15 m/s on mu = 0.8 (the car speeds up to about 25 m/s; peak beta about
// 7 deg). The car: FitTruthScenario (Table 1, cornering stiffness x0.9, yaw inertia x1.1).
Scenario ThrottleScenario() {
  Scenario s = test::FitTruthScenario("throttle_chirp", 15.0, 0.8, 30.0,
                                      ChirpSteering(95.0, 0.2, 1.5, 0.5, 30.0, 0.01));
  s.drive_torque_Nm = 60.0;
  return s;
}

FitTrace TraceOf(const Scenario& s, unsigned seed) {
  SyntheticTraceSpec spec;
  spec.scenario = s;
  spec.columns = {"steer_sw_deg", "vx_mps", "yaw_rate_radps", "ay_mps2"};
  spec.noise = {{"yaw_rate_radps", 0.004}, {"ay_mps2", 0.05}};
  spec.seed = seed;
  CsvTable table = MakeSyntheticTrace(spec);
  table.file = s.name + ".csv";
  return FitTraceFromTable(table);
}

double Estimate(const FitResult& r, const std::string& name) {
  for (const FitParameterReport& p : r.parameters) {
    if (p.name == name) return p.estimate;
  }
  return NAN;
}

TEST(FitThrottle, TheThrottleLogIsReproducedByTheTrueCarAndFits) {
  const Scenario s = ThrottleScenario();
  const SimulationResult run = Simulate(s, nullptr);
  ASSERT_EQ(run.status, RunStatus::kCompleted);
  EXPECT_NEAR(run.metrics.peak_abs_beta_rad * 180.0 / kPi, 7.0, 1.0);
  EXPECT_GT(run.final_state[kVx], 22.0);  // the throttle speeds the car up
  const FitTrace trace = TraceOf(s, 30);

  // The true car reproduces its own log (on main: R^2 -8.4, free-rolling wheels).
  FitOptions validate;
  validate.friction_coefficient = 0.8;
  const FitResult truth = FitVehicle({trace}, s.Plant(), validate);
  for (const FitChannelReport& c : truth.channels) {
    EXPECT_GT(c.after.r2, 0.99) << FitChannelColumn(c.channel);
  }

  // From Table 1 (C = 40000 N/rad, Iz = 2500, mu = 1): on main C = 80760, Iz = 5360, mu = 0.56.
  FitOptions options;
  options.free = {"cornering_stiffness_N_per_rad", "friction_coefficient", "yaw_inertia_kgm2"};
  const FitResult r = FitVehicle({trace}, PaperSedan(), options);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(Estimate(r, "cornering_stiffness_N_per_rad"), 36000.0, 0.05 * 36000.0);
  EXPECT_NEAR(Estimate(r, "yaw_inertia_kgm2"), 2750.0, 0.05 * 2750.0);
  EXPECT_NEAR(Estimate(r, "friction_coefficient"), 0.8, 0.05 * 0.8);
  EXPECT_TRUE(r.gate_passed) << (r.gate_failures.empty() ? "" : r.gate_failures.front());
}

// A transport delay shifts the response in time: with a delay d the yaw rate at t is the
// undelayed run's at t - d (up to the small difference in the coasting speed).
TEST(SteeringActuator, TheDelayShiftsTheResponseAndTheLagFollowsTheCommand) {
  Scenario s;
  s.name = "sine";
  s.vehicle = PaperSedan();
  s.initial_speed_mps = 20.0;
  s.friction.mu = 1.0;
  s.duration_s = 4.0;
  s.log_dt_s = 0.01;
  s.steering.kind = SteeringProfile::Kind::kSine;
  s.steering.start_s = 0.5;
  s.steering.amplitude_deg = 30.0;
  s.steering.period_s = 1.5;
  s.steering.cycles = 1;
  const SimulationResult plain = Simulate(s, nullptr);
  s.vehicle.steering_delay_s = 0.05;
  const SimulationResult delayed = Simulate(s, nullptr);
  double peak = 0, worst = 0;
  for (size_t k = 5; k < plain.trace.size(); ++k) {
    peak = std::max(peak, std::abs(plain.trace[k].yaw_rate_radps));
    worst = std::max(worst,
                     std::abs(delayed.trace[k].yaw_rate_radps - plain.trace[k - 5].yaw_rate_radps));
  }
  EXPECT_GT(peak, 0.1);
  EXPECT_LT(worst, 0.01 * peak);
  // The trace logs the command, undelayed.
  EXPECT_EQ(delayed.trace[100].delta_rw_rad, plain.trace[100].delta_rw_rad);

  // A first-order lag: the road wheels follow a held command as 1 - exp(-t/tau).
  VehicleParamsd p = PaperSedan();
  p.steering_lag_time_constant_s = 0.1;
  Stated x = InitialState(p, 20.0);
  Inputd u;
  u.delta_rw_rad = 0.02;
  for (double& m : u.mu) m = 1.0;
  Stated d;
  Derivative(x, u, p, &d);
  EXPECT_DOUBLE_EQ(d[kSteerLag], 0.02 / 0.1);
  p.steering_lag_time_constant_s = 0.0;
  Derivative(x, u, p, &d);
  EXPECT_EQ(d[kSteerLag], 0.0);
}

// The near-limit chirp on a car with a steering delay of 40 ms and a lag of 60 ms: the fit frees
// both (from 0) with the cornering stiffness and the yaw inertia and recovers all four.
TEST(SteeringActuator, TheFitRecoversTheDelayAndTheLag) {
  Scenario s = test::FitTruthScenario("chirp_actuator", 20.0, 0.8, 8.0,
                                      ChirpSteering(65.0, 0.2, 2.0, 0.5, 8.0, 0.01));
  s.vehicle.steering_delay_s = 0.04;
  s.vehicle.steering_lag_time_constant_s = 0.06;
  const FitTrace trace = TraceOf(s, 40);
  FitOptions options;
  options.friction_coefficient = 0.8;
  options.free = {"cornering_stiffness_N_per_rad", "yaw_inertia_kgm2", "steering_delay_s",
                  "steering_lag_time_constant_s"};
  const FitResult r = FitVehicle({trace}, PaperSedan(), options);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(Estimate(r, "cornering_stiffness_N_per_rad"), 36000.0, 0.02 * 36000.0);
  EXPECT_NEAR(Estimate(r, "yaw_inertia_kgm2"), 2750.0, 0.02 * 2750.0);
  EXPECT_NEAR(Estimate(r, "steering_delay_s"), 0.04, 0.1 * 0.04);
  EXPECT_NEAR(Estimate(r, "steering_lag_time_constant_s"), 0.06, 0.1 * 0.06);
  EXPECT_TRUE(r.gate_passed) << (r.gate_failures.empty() ? "" : r.gate_failures.front());
}

// Prescribed speed, decelerating at 4 m/s^2 with the front wheels steered: by default every wheel
// brakes (the front ones by their static load, more than the spin-down alone); with
// prescribed_brakes false (--no-brakes) each wheel only gets the torque that spins it down with the
// car, so the tires carry no longitudinal force, and nothing drives.
TEST(PrescribedSpeed, WithoutBrakesTheWheelsRollAlongWhereTheSpeedFalls) {
  const VehicleParamsd p = PaperSedan();
  State<double> x = InitialState(p, 20.0);
  const double dvx = -4.0, delta = 0.05;
  const double spin_down = -p.wheel_inertia_kgm2 * dvx / p.wheel_radius_m;  // per wheel, > 0
  Input<double> braked, rolling;
  PrescribedSpeedTorques(x, delta, dvx, p, true, &braked);
  PrescribedSpeedTorques(x, delta, dvx, p, false, &rolling);
  for (int i = 0; i < kNumWheels; ++i) {
    EXPECT_GT(braked.brake_torque_Nm[i], spin_down + 100.0) << i;
    EXPECT_DOUBLE_EQ(rolling.brake_torque_Nm[i], spin_down) << i;
    EXPECT_EQ(rolling.drive_torque_Nm[i], 0.0) << i;
  }
}

}  // namespace
}  // namespace yawlab
