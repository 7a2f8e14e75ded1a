// The MAC baseline (control/mac.h): the stiffness estimator on exact data and on the 8-DOF plant,
// its projection, the signs and rates of the certainty-equivalence law, the anti-windup freeze,
// and a run of the paper's slippery J-turn.
#include "control/mac.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "sim/io/scenario_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

constexpr double kPi = 3.14159265358979323846;

Scenario Shipped(const std::string& name) {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/" + name + ".json");
}

// Table 1's car at 20 m/s on mu = 0.9 whose plant differs from the nominal vehicle only by -15 %
// tire stiffness (the axle stiffness to find is 0.85 * 2 * 40000 N/rad), with a small steering
// input that keeps the tires linear (|ay| < 2.2 m/s^2).
Scenario LinearExcitation() {
  Scenario s = Shipped("jturn_slippery");
  s.name = "mac_linear_excitation";
  s.plant_factors = {{"cornering_stiffness_N_per_rad", 0.85}};
  s.initial_speed_mps = 20.0;
  s.friction.mu = 0.9;
  s.duration_s = 10.5;
  return s;
}

double PlantAxleStiffness(const Scenario& s) {
  return 2.0 * s.Plant().front_cornering_stiffness_N_per_rad;
}

// Runs `mac` on `s`, checking at every sample that the estimates stay within the projection
// bounds and that nothing the controller returns or logs is non-finite.
class CheckingController final : public Controller {
 public:
  explicit CheckingController(MacController* mac) : mac_(mac) {}
  std::string Name() const override { return mac_->Name(); }
  void Reset(const VehicleParamsd& vehicle) override {
    mac_->Reset(vehicle);
    const double nominal = 2.0 * vehicle.front_cornering_stiffness_N_per_rad;
    lo_ = mac_->config().min_stiffness_factor * nominal;
    hi_ = mac_->config().max_stiffness_factor * nominal;
  }
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override {
    const ActuatorCommand c = mac_->Step(m, dt_s, d);
    for (double x : {mac_->front_stiffness_N_per_rad(), mac_->rear_stiffness_N_per_rad()}) {
      if (!(x >= lo_ && x <= hi_)) ++out_of_bounds;
    }
    min_front = std::min(min_front, mac_->front_stiffness_N_per_rad());
    min_rear = std::min(min_rear, mac_->rear_stiffness_N_per_rad());
    bool finite = std::isfinite(c.afs_rad) && std::isfinite(d->chi) && std::isfinite(d->rho) &&
                  std::isfinite(d->u1_N) && std::isfinite(d->u2_Nm) &&
                  std::isfinite(d->mz_cmd_Nm) && std::isfinite(d->beta_est_rad) &&
                  std::isfinite(d->beta_dot_est_radps);
    for (double t : c.brake_torque_Nm) finite = finite && std::isfinite(t) && t >= 0.0;
    if (!finite) ++non_finite;
    return c;
  }
  void Applied(const ActuatorCommand& a) override { mac_->Applied(a); }

  long out_of_bounds = 0;
  long non_finite = 0;
  double min_front = 1e300, min_rear = 1e300;

 private:
  MacController* mac_;
  double lo_ = 0, hi_ = 0;
};

TEST(AxleStiffnessEstimator, RecoversKnownStiffnessesFromExactRegressionData) {
  const VehicleParamsd p;
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
  AxleStiffnessEstimator est(p, MacConfig{});
  const double cf = 61000.0, cr = 73000.0;  // both inside [16000, 120000]
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> alpha(-0.03, 0.03);
  for (int k = 0; k < 20000; ++k) {  // 20 s at 1 ms
    StiffnessRegression x;
    x.alpha_front_rad = alpha(rng);
    x.alpha_rear_rad = alpha(rng);
    x.force_N = cf * x.alpha_front_rad + cr * x.alpha_rear_rad;
    x.moment_Nm = a * cf * x.alpha_front_rad - b * cr * x.alpha_rear_rad;
    est.Update(x, 1e-3);
  }
  EXPECT_NEAR(est.front_N_per_rad(), cf, 1e-3 * cf);
  EXPECT_NEAR(est.rear_N_per_rad(), cr, 1e-3 * cr);
}

TEST(AxleStiffnessEstimator, ProjectionKeepsEstimatesWithinTheirPhysicalBounds) {
  const VehicleParamsd p;
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
  AxleStiffnessEstimator est(p, MacConfig{});
  EXPECT_DOUBLE_EQ(est.nominal_N_per_rad(), 80000.0);
  EXPECT_DOUBLE_EQ(est.min_N_per_rad(), 16000.0);
  EXPECT_DOUBLE_EQ(est.max_N_per_rad(), 120000.0);
  // Data from a car with 3x the front and 0.05x the rear stiffness: the unconstrained gradient
  // would leave the box on both sides.
  const double cf = 3.0 * 80000.0, cr = 0.05 * 80000.0;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> alpha(-0.05, 0.05);
  for (int k = 0; k < 20000; ++k) {
    StiffnessRegression x;
    x.alpha_front_rad = alpha(rng);
    x.alpha_rear_rad = alpha(rng);
    x.force_N = cf * x.alpha_front_rad + cr * x.alpha_rear_rad;
    x.moment_Nm = a * cf * x.alpha_front_rad - b * cr * x.alpha_rear_rad;
    est.Update(x, 1e-3);
    ASSERT_GE(est.front_N_per_rad(), est.min_N_per_rad());
    ASSERT_LE(est.front_N_per_rad(), est.max_N_per_rad());
    ASSERT_GE(est.rear_N_per_rad(), est.min_N_per_rad());
    ASSERT_LE(est.rear_N_per_rad(), est.max_N_per_rad());
  }
  EXPECT_DOUBLE_EQ(est.front_N_per_rad(), est.max_N_per_rad());
  EXPECT_DOUBLE_EQ(est.rear_N_per_rad(), est.min_N_per_rad());
}

// With a perfect model, the closed loop of B*u = x_m_dot - A*x - E*delta - K*(x - x_m) is
// e_dot = -K*e: each error decays at its own rate, uncoupled. Integrated on the linear bicycle
// model itself, at 22 m/s with a steering input.
TEST(MacControlLaw, WithAPerfectModelTheErrorsDecayAtTheChosenRates) {
  const VehicleParamsd p;
  const double vx = 22.0, delta = 0.03, k_beta = 5.0, k_r = 20.0;
  const LinearBicycleModel s = MakeLinearBicycleModel(p, 70000.0, 90000.0, vx);
  const double beta_m = -0.01, r_m = 0.2;
  double beta = beta_m + 0.02, r = r_m - 0.05;
  const double dt = 1e-5;
  for (int k = 0; k < 20000; ++k) {  // 0.2 s
    ModelFollowingTarget t;
    t.beta_rad = beta;
    t.r_radps = r;
    t.beta_m_rad = beta_m;
    t.r_m_radps = r_m;
    t.delta_front_rad = delta;
    const ModelFollowingInput u =
        SolveModelFollowing(s, MakeModelFollowingDemand(s, t, k_beta, k_r));
    const double beta_dot = s.a11 * beta + s.a12 * r + s.e1 * delta + s.b11 * u.ddelta_rad;
    const double r_dot =
        s.a21 * beta + s.a22 * r + s.e2 * delta + s.b21 * u.ddelta_rad + s.b22 * u.mz_Nm;
    beta += dt * beta_dot;
    r += dt * r_dot;
  }
  EXPECT_NEAR((beta - beta_m) / 0.02, std::exp(-k_beta * 0.2), 1e-3);
  EXPECT_NEAR((r - r_m) / -0.05, std::exp(-k_r * 0.2), 1e-3);
}

// Signs, derived from the SAE axes (y right; r > 0 and Mz > 0 turn right): in a right turn an
// oversteering car has its tail out to the left, beta < 0, and yaws faster than r_d. Where the
// model's own motion is what the reference wants (x_m_dot = A*x + E*delta), only the feedback
// acts: u = B^-1 * (-K e), with B^-1 = [m vx/Cf, 0; -a m vx, Izz]. The sideslip row asks for more
// front force (ddelta > 0: beta_dot = ... + Cf/(m vx)*ddelta pulls beta back up toward the bound);
// the yaw row asks Mz = -Izz*k_r*(r - r_d) - a*Cf*ddelta < 0: a moment to the left, both for the
// excess yaw rate and to cancel the yaw moment of the extra front force.
TEST(MacControlLaw, OversteerInARightTurnAsksForMoreFrontForceAndANegativeYawMoment) {
  const VehicleParamsd p;
  const double vx = 22.0, delta = 0.07, bound = 0.078;
  const LinearBicycleModel s = MakeLinearBicycleModel(p, 80000.0, 80000.0, vx);
  ModelFollowingTarget t;
  t.beta_rad = -0.12;
  t.r_radps = 0.30;
  t.beta_m_rad = -bound;  // clamp(beta, -bound, bound)
  t.r_m_radps = 0.15;
  t.delta_front_rad = delta;
  t.beta_m_dot_radps = s.a11 * t.beta_rad + s.a12 * t.r_radps + s.e1 * delta;
  t.r_m_dot_radps2 = s.a21 * t.beta_rad + s.a22 * t.r_radps + s.e2 * delta;
  const ModelFollowingInput u = SolveModelFollowing(s, MakeModelFollowingDemand(s, t, 5.0, 20.0));
  EXPECT_GT(u.ddelta_rad, 0.0);
  EXPECT_LT(u.mz_Nm, 0.0);
  const double m_vx = p.mass_kg * vx;
  EXPECT_NEAR(u.ddelta_rad, m_vx / 80000.0 * 5.0 * (0.12 - bound), 1e-12);
  EXPECT_NEAR(u.mz_Nm,
              -p.yaw_inertia_kgm2 * 20.0 * 0.15 - p.cg_to_front_axle_m * 80000.0 * u.ddelta_rad,
              1e-8);

  // Understeer in the same turn (beta inside its bound, r below r_d): no AFS from the sideslip
  // row, a moment to the right.
  t.beta_rad = t.beta_m_rad = -0.02;
  t.r_radps = 0.10;
  t.beta_m_dot_radps = s.a11 * t.beta_rad + s.a12 * t.r_radps + s.e1 * delta;
  t.r_m_dot_radps2 = s.a21 * t.beta_rad + s.a22 * t.r_radps + s.e2 * delta;
  const ModelFollowingInput w = SolveModelFollowing(s, MakeModelFollowingDemand(s, t, 5.0, 20.0));
  EXPECT_NEAR(w.ddelta_rad, 0.0, 1e-15);
  EXPECT_GT(w.mz_Nm, 0.0);
}

// The whole controller in a steady state of its own nominal model with the driver's angle delta
// (so the feedforward cancels): at 22 m/s on mu = 0.4, delta = 0.1 rad gives the linear steady
// state beta = -0.11 rad (beyond the bound 0.078) and r = 0.89 rad/s (r_d = 0.15): oversteer
// relative to what the road allows. The moment must point left and brake the rear-left wheel
// only; the mirrored left turn brakes the rear right.
struct SteadyState {
  double beta_rad, r_radps;
};
SteadyState LinearSteadyState(const VehicleParamsd& p, double vx, double delta) {
  const double c = 2.0 * p.front_cornering_stiffness_N_per_rad;
  const LinearBicycleModel s = MakeLinearBicycleModel(p, c, c, vx);
  // A*x = -E*delta.
  const double det = s.a11 * s.a22 - s.a12 * s.a21;
  const double r1 = -s.e1 * delta, r2 = -s.e2 * delta;
  return {(r1 * s.a22 - s.a12 * r2) / det, (s.a11 * r2 - s.a21 * r1) / det};
}

Measurement SteadyMeasurement(const VehicleParamsd& p, double vx, double delta, double mu) {
  const SteadyState x = LinearSteadyState(p, vx, delta);
  Measurement m;
  m.vx_mps = vx;
  m.yaw_rate_radps = x.r_radps;
  m.ay_mps2 = vx * x.r_radps;  // beta_dot = 0
  m.delta_driver_rad = delta;
  m.steer_sw_deg = delta * p.steering_ratio * 180.0 / kPi;
  m.omega_radps.fill(vx / p.wheel_radius_m);
  m.truth.beta_rad = x.beta_rad;
  m.truth.mu.fill(mu);
  return m;
}

TEST(MacController, OversteerInARightTurnBrakesTheRearLeftWheelAndTheMirrorTheRearRight) {
  const VehicleParamsd p;
  for (double delta : {0.1, -0.1}) {
    for (MacAllocation allocation : {MacAllocation::kWeighted, MacAllocation::kFull}) {
      MacConfig c;
      c.use_true_beta = true;
      c.adaptation = false;         // the nominal model, whose steady state this is
      c.roll_compensation = false;  // no roll steer in that steady state
      c.allocation = allocation;
      c.friction.source = FrictionSource::kTrue;             // the steady state's mu = 0.4
      c.coordination.boundary = PhasePlaneBoundary::kFixed;  // the paper's chi
      MacController mac(c);
      Scenario scenario;
      scenario.vehicle = p;
      mac.Reset(scenario.vehicle);
      Measurement m = SteadyMeasurement(p, 22.0, delta, 0.4);
      const SteadyState x = LinearSteadyState(p, 22.0, delta);
      ASSERT_NEAR(std::abs(x.beta_rad), 0.11, 0.005);
      ControllerDiagnostics d;
      ActuatorCommand cmd;
      for (int k = 0; k < 500; ++k) {  // 0.5 s: the reference filters settle (10 time constants)
        m.t_s = k * 1e-3;
        d = ControllerDiagnostics();
        cmd = mac.Step(m, 1e-3, &d);
        mac.Applied(cmd);
      }
      SCOPED_TRACE(std::string(MacAllocationName(allocation)) + " delta " + std::to_string(delta));
      const bool right_turn = delta > 0;
      EXPECT_EQ(d.rho, 1.0);  // chi = 9.549*0.11 > chi_high
      if (right_turn) {
        EXPECT_LT(d.mz_cmd_Nm, -100.0);
        EXPECT_GT(cmd.brake_torque_Nm[kRl], 0.0);
        EXPECT_EQ(cmd.brake_torque_Nm[kRr], 0.0);
      } else {
        EXPECT_GT(d.mz_cmd_Nm, 100.0);
        EXPECT_GT(cmd.brake_torque_Nm[kRr], 0.0);
        EXPECT_EQ(cmd.brake_torque_Nm[kRl], 0.0);
      }
      EXPECT_EQ(cmd.brake_torque_Nm[kFl], 0.0);
      EXPECT_EQ(cmd.brake_torque_Nm[kFr], 0.0);
      if (allocation == MacAllocation::kFull) {  // the exact solution: AFS toward the turn
        EXPECT_GT(cmd.afs_rad * delta, 0.0);
      }
    }
  }
}

// Anti-windup: a sample whose command the actuators did not reach is followed by one without
// adaptation (unless freeze_on_saturation is off).
TEST(MacController, ASaturatedSampleFreezesTheNextAdaptationStep) {
  const VehicleParamsd p;
  for (bool freeze : {true, false}) {
    MacConfig c;
    c.freeze_on_saturation = freeze;
    MacController mac(c);
    Scenario scenario;
    scenario.vehicle = p;
    mac.Reset(scenario.vehicle);
    Measurement m = SteadyMeasurement(p, 22.0, 0.03, 0.9);
    ControllerDiagnostics d;
    ActuatorCommand cmd = mac.Step(m, 1e-3, &d);
    ASSERT_EQ(mac.adapted_samples(), 1);
    ActuatorCommand applied = cmd;
    applied.afs_rad += 0.001;  // the rate limit held the AFS back
    mac.Applied(applied);
    cmd = mac.Step(m, 1e-3, &d);
    EXPECT_EQ(mac.adapted_samples(), freeze ? 1 : 2);
    mac.Applied(cmd);  // reached
    cmd = mac.Step(m, 1e-3, &d);
    EXPECT_EQ(mac.adapted_samples(), freeze ? 2 : 3);
    applied = cmd;
    applied.brake_torque_Nm[kRl] = cmd.brake_torque_Nm[kRl] + 50.0;  // a brake off its command
    mac.Applied(applied);
    mac.Step(m, 1e-3, &d);
    EXPECT_EQ(mac.adapted_samples(), freeze ? 2 : 4);
  }
}

// (1) The estimates move from the nominal 80000 N/rad toward the plant's 68000 N/rad on the
// driver's excitation alone (control outputs off): a 15 deg steering-wheel sine of period 2 s,
// with the default configuration (observer, observer rebase, roll model). Measured after 10 s:
// 71360 and 69540 N/rad (+4.9 %, +2.3 %). With the observer the result depends on the frequency
// content (exploratory runs, 12 s): a chirp 0.2 -> 2 Hz gives -8 % and +7 %, a 1 Hz sine -11 %
// (front), a 2 Hz sine +14 % (rear), because the observer's beta errors grow with frequency.
TEST(MacController, StiffnessEstimatesConvergeTowardThePlantOnASmallSineSteer) {
  Scenario s = LinearExcitation();
  s.steering.kind = SteeringProfile::Kind::kSine;
  s.steering.start_s = 0.5;
  s.steering.amplitude_deg = 15.0;
  s.steering.period_s = 2.0;
  s.steering.cycles = 5.0;
  MacConfig c;
  c.adapt_only = true;
  MacController mac(c);
  CheckingController check(&mac);
  const SimulationResult r = Simulate(s, &check);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_LT(r.metrics.peak_abs_ay_mps2, 2.2);  // linear tires
  EXPECT_EQ(r.metrics.afs_effort_rad_s, 0.0);  // adapt_only commands nothing
  EXPECT_EQ(r.metrics.brake_effort_Nms, 0.0);
  EXPECT_EQ(check.non_finite, 0);
  const double plant = PlantAxleStiffness(s), nominal = 80000.0;
  ASSERT_DOUBLE_EQ(plant, 68000.0);
  EXPECT_GT(mac.adapted_samples(), 5000);
  for (double est : {mac.front_stiffness_N_per_rad(), mac.rear_stiffness_N_per_rad()}) {
    EXPECT_NEAR(est, plant, 0.10 * plant);
    EXPECT_LT(std::abs(est - plant), std::abs(nominal - plant));
  }
}

// The same with the plant's true sideslip (ablation use_true_beta) on a broadband input, a chirp
// 0.2 -> 2 Hz: with beta exact, the regression is exact up to the tire lag, load transfer and roll
// (measured: -3.6 % and -2.7 % after 10 s).
TEST(MacController, WithTheTrueSideslipTheEstimatesConvergeWithinFivePercentOnAChirp) {
  Scenario s = LinearExcitation();
  s.steering.kind = SteeringProfile::Kind::kTable;
  const double f0 = 0.2, f1 = 2.0, t0 = 0.5, t1 = s.duration_s;
  for (double t = 0.0; t <= t1 + 1e-9; t += 0.005) {
    const double tt = std::max(t - t0, 0.0);
    const double phase = 2.0 * kPi * (f0 * tt + 0.5 * (f1 - f0) / (t1 - t0) * tt * tt);
    s.steering.table_time_s.push_back(t);
    s.steering.table_steer_deg.push_back(15.0 * std::sin(phase));
  }
  MacConfig c;
  c.adapt_only = true;
  c.use_true_beta = true;
  MacController mac(c);
  const SimulationResult r = Simulate(s, &mac);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_LT(r.metrics.peak_abs_ay_mps2, 2.5);
  const double plant = PlantAxleStiffness(s);
  EXPECT_NEAR(mac.front_stiffness_N_per_rad(), plant, 0.05 * plant);
  EXPECT_NEAR(mac.rear_stiffness_N_per_rad(), plant, 0.05 * plant);
}

// (4) The paper's comparison scenario, clean and with the gyro and accelerometer noise of the
// observer tests. Asserted: the run completes, nothing is non-finite, the estimates stay in their
// bounds at every sample. Reported, not asserted: the figures.
TEST(MacController, SlipperyJTurnRunsToTheEndWithFiniteOutputsAndBoundedEstimates) {
  for (bool noisy : {false, true}) {
    Scenario s = Shipped("jturn_slippery");
    if (noisy) {
      s.sensors.yaw_rate_noise_radps = 0.004;
      s.sensors.ay_noise_mps2 = 0.05;
      s.sensors.ax_noise_mps2 = 0.05;
    }
    MacController mac;
    CheckingController check(&mac);
    const SimulationResult r = Simulate(s, &check);
    SCOPED_TRACE(noisy ? "noisy" : "clean");
    EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
    EXPECT_EQ(check.non_finite, 0);
    EXPECT_EQ(check.out_of_bounds, 0);
    std::printf(
        "jturn_slippery mac (%s): %s, peak |beta| %.4f rad, yaw-rate RMS error %.4f rad/s, "
        "brake effort %.0f N*m*s, AFS effort %.3f rad*s, AFS chattering %.3f rad/s; final Cf %.0f "
        "(min %.0f), Cr %.0f (min %.0f) N/rad\n",
        noisy ? "noisy" : "clean", RunStatusName(r.status), r.metrics.peak_abs_beta_rad,
        r.metrics.yaw_rate_rms_error_radps, r.metrics.brake_effort_Nms, r.metrics.afs_effort_rad_s,
        r.metrics.afs_chattering_radps, mac.front_stiffness_N_per_rad(), check.min_front,
        mac.rear_stiffness_N_per_rad(), check.min_rear);
    const std::string tag = noisy ? "_noisy" : "";
    RecordProperty("peak_abs_beta_rad" + tag, std::to_string(r.metrics.peak_abs_beta_rad));
    RecordProperty("yaw_rate_rms_error_radps" + tag,
                   std::to_string(r.metrics.yaw_rate_rms_error_radps));
  }
}

}  // namespace
}  // namespace yawlab
