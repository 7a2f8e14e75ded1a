// The MSMC upper layer and its coordination (control/msmc.h): allocation, signs, sliding, and the
// issue's acceptance figures on the paper's scenarios with the shipped default.
#include "control/msmc.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/io/controller_io.h"
#include "control/nominal_model.h"
#include "model/units.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

Scenario Shipped(const std::string& name) {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/" + name + ".json");
}

// A right turn at 22 m/s on mu = 0.4 (the plant's truth), free-rolling wheels.
Measurement RightTurnOnMu04(double yaw_rate_radps, double ay_mps2, double beta_rad) {
  Measurement m;
  m.vx_mps = 22.0;
  m.yaw_rate_radps = yaw_rate_radps;
  m.ay_mps2 = ay_mps2;
  m.delta_driver_rad = 0.07;
  m.truth.mu = {0.4, 0.4, 0.4, 0.4};
  m.truth.beta_rad = beta_rad;
  for (double& w : m.omega_radps) w = 22.0 / 0.3;
  return m;
}

AllocationProblem YawRowOnly(double rho) {
  const VehicleParamsd p;
  const double m_vx = p.mass_kg * 20.0, izz = p.yaw_inertia_kgm2;
  AllocationProblem q;
  q.ws1 = 0.0;  // inside the sideslip bound
  q.ws2 = izz;
  q.g11 = 1 / m_vx;
  q.g21 = p.cg_to_front_axle_m / izz;
  q.g22 = 1 / izz;
  q.v1 = 0.0;
  q.v2 = -0.5;  // rad/s^2: less yaw wanted
  q.wu1 = (rho + 1e-4) / (2 * p.front_cornering_stiffness_N_per_rad);
  q.wu2 = (1 - rho + 1e-4) / (0.5 * p.track_width_m * 3000);
  q.u1_max = 7000;
  q.u2_max = 4400;
  return q;
}

TEST(Allocation, RhoMovesTheYawMomentFromAfsToDyc) {
  const VehicleParamsd p;
  double u1, u2;
  SolveAllocation(YawRowOnly(0.0), &u1, &u2);
  const double wanted = p.yaw_inertia_kgm2 * -0.5;  // N*m
  EXPECT_NEAR(p.cg_to_front_axle_m * u1 + u2, wanted, 1e-6 * std::abs(wanted));
  EXPECT_LT(std::abs(u2), 0.01 * std::abs(wanted));  // rho = 0: AFS does it
  SolveAllocation(YawRowOnly(1.0), &u1, &u2);
  EXPECT_NEAR(p.cg_to_front_axle_m * u1 + u2, wanted, 1e-6 * std::abs(wanted));
  EXPECT_LT(std::abs(p.cg_to_front_axle_m * u1), 0.01 * std::abs(wanted));  // rho = 1: DYC
}

TEST(Allocation, RespectsTheActuatorLimitsAndUsesTheOtherActuator) {
  AllocationProblem q = YawRowOnly(0.0);
  q.v2 = -8.0;  // more than AFS alone can give
  double u1, u2;
  SolveAllocation(q, &u1, &u2);
  EXPECT_NEAR(u1, -q.u1_max, 1e-9);
  EXPECT_LT(u2, -100.0);  // the rest goes to the brakes
  EXPECT_GE(u2, -q.u2_max);
  q.v2 = -100.0;  // beyond both
  SolveAllocation(q, &u1, &u2);
  EXPECT_NEAR(u1, -q.u1_max, 1e-9);
  EXPECT_NEAR(u2, -q.u2_max, 1e-9);
  q.u2_max = 0.0;  // AFS-only ablation
  q.v2 = -8.0;
  SolveAllocation(q, &u1, &u2);
  EXPECT_EQ(u2, 0.0);
}

TEST(Allocation, OutsideTheBoundBothRowsAreMetExactly) {
  AllocationProblem q = YawRowOnly(0.5);
  q.ws1 = 1.0 * 1280 * 20;
  q.v1 = 0.05;
  double u1, u2;
  SolveAllocation(q, &u1, &u2);
  EXPECT_NEAR(q.g11 * u1, q.v1, 1e-6);
  EXPECT_NEAR(q.g21 * u1 + q.g22 * u2, q.v2, 1e-6);
}

// An oversteering state of a right turn (yaw rate above the reference): less yaw is wanted, so
// the yaw moment is negative (left rear brake) and AFS steers left.
TEST(Msmc, OversteerInARightTurnBrakesTheLeftRearAndSteersLeft) {
  const Scenario s = Shipped("jturn_slippery");
  for (CoordinationMode mode : {CoordinationMode::kBoundedBeta, CoordinationMode::kFull}) {
    MsmcConfig c;
    c.mode = mode;
    c.use_true_beta = true;
    c.friction.source = FrictionSource::kTrue;
    MsmcController ctl(c);
    ctl.Reset(s.vehicle);
    // The reference saturates near 0.15 rad/s on mu = 0.4.
    const Measurement m = RightTurnOnMu04(0.3, 3.5, -0.02);
    ControllerDiagnostics d;
    ActuatorCommand cmd;
    for (int k = 0; k < 200; ++k) cmd = ctl.Step(m, 1e-3, &d);  // let the reference settle
    EXPECT_GT(d.s2, 0.0);
    EXPECT_LT(d.u2_Nm, 0.0);
    EXPECT_LT(cmd.afs_rad, 0.0);
    EXPECT_GT(cmd.brake_torque_Nm[kRl], 0.0);
    EXPECT_EQ(cmd.brake_torque_Nm[kRr], 0.0);
  }
}

// On the nominal plant (no mismatch), with the truth's beta and actuators that are not the
// bottleneck, the upper layer drives the yaw-rate surface into its boundary layer |S2| < phi2 and
// keeps it there while the J-turn holds; the sideslip stays inside its bound (S1 = 0).
// (Mode `full` does not: its sideslip row is driven by U1 alone, which then steers against the
// driver; docs/controller.md and the README's results.)
TEST(Msmc, DrivesTheYawSurfaceIntoTheBoundaryLayerOnTheNominalModel) {
  Scenario s = Shipped("dlc_gravel");
  s.plant_factors.clear();
  s.steering = Shipped("jturn_slippery").steering;
  s.steering.amplitude_deg = 40.0;
  s.duration_s = 5.0;
  MsmcConfig c;
  c.use_true_beta = true;
  c.friction.source = FrictionSource::kTrue;
  c.limits.afs_max_rad = 0.5;
  c.limits.brake_max_Nm = 1e5;
  c.slip.max_brake_slip = 0.3;
  SimulationOptions o;
  o.actuator_limits = c.limits;
  o.actuator_limits.afs_rate_max_radps = 100.0;
  o.actuator_limits.brake_rate_max_Nm_per_s = 1e7;
  MsmcController ctl(c);
  const SimulationResult r = Simulate(s, &ctl, o);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  int checked = 0;
  for (const TraceRow& row : r.trace) {
    if (row.t_s < 1.2) continue;  // reaching phase: the steering ramp
    EXPECT_LT(std::abs(row.diagnostics.s2), c.phi2_radps) << "t " << row.t_s;
    EXPECT_EQ(row.diagnostics.s1, 0.0) << "t " << row.t_s;
    ++checked;
  }
  EXPECT_GT(checked, 300);
  EXPECT_LT(r.metrics.yaw_rate_rms_error_radps, 0.01);
}

// A car sliding out of a right turn (beta below -bound) whose yaw rate is below the reference:
// the yaw row alone would ask for more yaw, which grows the slide. Beyond the sideslip bound no
// actuator yaws the car that way: the brakes' moment and the total moment have the sign of S1.
TEST(Msmc, BeyondTheSideslipBoundNothingYawsTheCarIntoTheSpin) {
  const Scenario s = Shipped("jturn_slippery");
  for (SideslipChannel channel : {SideslipChannel::kYawRate, SideslipChannel::kLateralForce}) {
    MsmcConfig c;
    c.use_true_beta = true;
    c.friction.source = FrictionSource::kTrue;
    c.sideslip_channel = channel;
    MsmcController ctl(c);
    ctl.Reset(s.vehicle);
    // Yaw rate below the 0.15 rad/s reference; the bound is atan(0.02*0.4*g) = 0.078 rad.
    const Measurement m = RightTurnOnMu04(0.05, 3.5, -0.15);
    ControllerDiagnostics d;
    for (int k = 0; k < 200; ++k) ctl.Step(m, 1e-3, &d);
    SCOPED_TRACE(SideslipChannelName(channel));
    ASSERT_LT(d.s1, 0.0);
    EXPECT_GE(d.u2_Nm * d.s1, 0.0) << "u2 " << d.u2_Nm;
    EXPECT_GE((s.vehicle.cg_to_front_axle_m * d.u1_N + d.u2_Nm) * d.s1, 0.0);
  }
}

// Inside the bound a small yaw-rate error within the deadband leaves the car alone, and the brakes
// join only once the error exceeds brake_engage_radps, then stay until it falls below the release
// level (hysteresis).
TEST(Msmc, TheDeadbandLeavesSmallErrorsAloneAndTheBrakesEngageWithHysteresis) {
  const Scenario s = Shipped("jturn_slippery");
  MsmcConfig c;
  c.use_true_beta = true;
  c.friction.source = FrictionSource::kTrue;
  c.oversteer_deadband_share = 0.13;  // of 0.85*0.4*g/22 = 0.149 rad/s: 0.019 rad/s
  c.brake_engage_radps = 0.1;
  c.brake_release_ratio = 0.5;
  c.coordination.chi_low = 0.0;  // rho = 1: the allocation prefers the brakes when it may
  c.coordination.chi_high = 0.01;
  MsmcController ctl(c);
  ctl.Reset(s.vehicle);
  Measurement m = RightTurnOnMu04(0.0, 3.0, -0.02);
  ControllerDiagnostics d;
  const auto settle = [&](double r) {
    m.yaw_rate_radps = r;
    ActuatorCommand cmd;
    for (int k = 0; k < 200; ++k) cmd = ctl.Step(m, 1e-3, &d);
    return cmd;
  };
  const double r_d = 0.85 * 0.4 * 9.81 / 22.0;
  ActuatorCommand cmd = settle(r_d + 0.015);  // within the band
  EXPECT_EQ(d.s2, 0.0);
  EXPECT_EQ(cmd.afs_rad, 0.0);
  EXPECT_EQ(d.mz_cmd_Nm, 0.0);
  cmd = settle(r_d + 0.07);  // beyond the band, below the engagement level: AFS only
  EXPECT_GT(d.s2, 0.0);
  EXPECT_LT(cmd.afs_rad, 0.0);
  EXPECT_EQ(d.mz_cmd_Nm, 0.0);
  cmd = settle(r_d + 0.15);  // engaged
  EXPECT_LT(d.mz_cmd_Nm, 0.0);
  cmd = settle(r_d + 0.07);  // still engaged: above the release level 0.05
  EXPECT_LT(d.mz_cmd_Nm, 0.0);
  cmd = settle(r_d + 0.04);  // released
  EXPECT_EQ(d.mz_cmd_Nm, 0.0);
}

// The friction-drop reserve (MsmcConfig::reserve_friction): once the car yaws beyond
// r_low + sqrt(2 alpha (beta_max - |beta|)), a ceiling that falls as the sideslip grows, its target
// is capped there and it gets no deadband; with reserve_time_constant_s only a sustained excess
// counts.
TEST(Msmc, TheFrictionDropReserveCapsTheTargetOfACarYawingBeyondIt) {
  const Scenario s = Shipped("jturn_slippery");
  MsmcConfig c;
  c.use_true_beta = true;
  c.friction.source = FrictionSource::kTrue;
  c.oversteer_deadband_share = 0.3;
  c.understeer_deadband_share = 0.3;
  c.coordination.chi_low = 0.0;  // rho = 1: the allocation prefers the brakes when it may
  c.coordination.chi_high = 0.01;
  const auto run = [&](const MsmcConfig& config, double yaw_rate, double beta, int steps) {
    MsmcController ctl(config);
    ctl.Reset(s.vehicle);
    Measurement m = RightTurnOnMu04(yaw_rate, 8.0, beta);
    m.truth.mu = {1.0, 1.0, 1.0, 1.0};  // a dry road: the adhesion-limited target is high
    m.delta_driver_rad = 0.1;
    ControllerDiagnostics d;
    for (int k = 0; k < steps; ++k) ctl.Step(m, 1e-3, &d);
    return d;
  };
  const double g = 9.81, vx = 22.0;
  const double open_target = run(c, 0.3, -0.02, 1000).yaw_rate_target_radps;
  ASSERT_GT(open_target, 0.85 * g / vx - 1e-3);  // on the adhesion bound, about 0.379 rad/s

  MsmcConfig reserve = c;
  reserve.reserve_friction = 0.2;
  reserve.reserve_yaw_decel_radps2 = 0.12;
  reserve.reserve_sideslip_rad = 0.26;
  const auto ceiling = [&](double beta) {
    return 0.2 * g / vx + std::sqrt(2.0 * 0.12 * (0.26 - std::abs(beta)));
  };
  ASSERT_LT(ceiling(-0.02), open_target - 0.04);
  ASSERT_LT(ceiling(-0.15), ceiling(-0.02) - 0.05);
  // Below the ceiling the target is the open one; beyond it, the ceiling of that sideslip.
  EXPECT_NEAR(run(reserve, ceiling(-0.02) - 0.02, -0.02, 1000).yaw_rate_target_radps, open_target,
              1e-9);
  EXPECT_NEAR(run(reserve, ceiling(-0.02) + 0.02, -0.02, 1000).yaw_rate_target_radps,
              ceiling(-0.02), 1e-6);
  EXPECT_NEAR(run(reserve, ceiling(-0.15) + 0.02, -0.15, 1000).yaw_rate_target_radps,
              ceiling(-0.15), 1e-6);
  // 0.02 rad/s beyond the ceiling, inside the open target's understeer band: left alone without
  // the reserve, braked against the yaw with it.
  const double r = ceiling(-0.02) + 0.02;
  const ControllerDiagnostics open = run(c, r, -0.02, 1000);
  EXPECT_EQ(open.s2, 0.0);
  EXPECT_EQ(open.mz_cmd_Nm, 0.0);
  const ControllerDiagnostics capped = run(reserve, r, -0.02, 1000);
  EXPECT_NEAR(capped.s2, 0.02, 1e-6);
  EXPECT_LT(capped.mz_cmd_Nm, 0.0);
  // With a 0.2 s time constant, 50 ms beyond the ceiling is not yet sustained; 1 s is.
  MsmcConfig slow = reserve;
  slow.reserve_time_constant_s = 0.2;
  EXPECT_NEAR(run(slow, r, -0.02, 50).yaw_rate_target_radps,
              run(c, r, -0.02, 50).yaw_rate_target_radps, 1e-9);
  EXPECT_NEAR(run(slow, r, -0.02, 1000).yaw_rate_target_radps, ceiling(-0.02), 1e-6);
}

// afs_rate_share: the reaching term asked of the AFS lies on the switching curve of its rate
// limit, |b*(delta - delta_eq)| <= sqrt(2*b*q*R*|S2|) with b = a*2*C_alpha/Izz, where delta_eq
// is the command without reaching term (K2 = 0). Without the curve the same small yaw-rate error
// (0.01 rad/s in a boundary layer of 0.003 rad/s) asks for the AFS's whole 5 deg, which at
// 40 deg/s takes 0.125 s to take back: the lag with which the AFS and the driver cycle in
// ISO 3888-1.
TEST(Msmc, TheAfsRateShareKeepsTheReachingTermOnTheRateLimitsSwitchingCurve) {
  const Scenario s = Shipped("jturn_slippery");
  const VehicleParamsd& p = s.vehicle;
  const auto afs_command = [&](double k2, double share, double* s2) {
    MsmcConfig c;
    c.use_true_beta = true;
    c.friction.source = FrictionSource::kTrue;
    c.coordination.rho_fixed = true;  // AFS only
    c.coordination.rho_fixed_value = 0.0;
    c.k2_radps2 = k2;
    c.phi2_radps = 0.003;
    c.afs_rate_share = share;
    MsmcController ctl(c);
    ctl.Reset(s.vehicle);
    const double r_d = 0.85 * 0.4 * 9.81 / 22.0;
    const Measurement m = RightTurnOnMu04(r_d + 0.01, 3.0, -0.02);
    ControllerDiagnostics d;
    ActuatorCommand cmd;
    for (int k = 0; k < 200; ++k) cmd = ctl.Step(m, 1e-3, &d);  // let the reference settle
    *s2 = d.s2;
    return cmd.afs_rad;
  };
  double s2 = 0.0;
  const double delta_eq = afs_command(0.0, 0.0, &s2);
  const double b =
      p.cg_to_front_axle_m * 2.0 * p.front_cornering_stiffness_N_per_rad / p.yaw_inertia_kgm2;
  const double rate = ActuatorLimits().afs_rate_max_radps;
  const double without = afs_command(27.6, 0.0, &s2) - delta_eq;
  ASSERT_GT(s2, 0.005);
  const double curve = std::sqrt(2.0 * b * 0.5 * rate * s2) / b;  // rad of AFS
  EXPECT_LT(without, -3.0 * curve);  // the whole 5 deg, less the equivalent angle
  const double with = afs_command(27.6, 0.5, &s2) - delta_eq;
  EXPECT_LT(with, -0.99 * curve);  // on the curve: less yaw, as the error asks
  EXPECT_GT(with, -1.01 * curve);
}

// The vehicle boundary of eq. 50: beta_max is where the rear axle's parabola (eq. 28) peaks at its
// static load, so its slope there is zero and just below it positive; it scales with mu.
TEST(PhasePlane, TheVehicleBoundaryPassesThroughTheRearAxlesPeakSlipAngle) {
  const VehicleParamsd p;
  const double rear_load = p.mass_kg * p.gravity_mps2 * p.cg_to_front_axle_m / p.wheelbase_m();
  for (double mu : {0.2, 0.4, 1.0}) {
    const PhasePlaneCoefficients c = VehiclePhasePlane(p, mu, 22.2);
    const double beta_max = 1.0 / c.beta_coefficient;
    const double c_axle = 2.0 * p.front_cornering_stiffness_N_per_rad;
    EXPECT_NEAR(ParabolicAxleSlope(0.9999 * beta_max, c_axle, rear_load, mu), 0.0, 2e-4 * c_axle);
    EXPECT_GT(ParabolicAxleSlope(0.9 * beta_max, c_axle, rear_load, mu), 0.05 * c_axle);
    EXPECT_NEAR(ParabolicAxleForce(beta_max, c_axle, rear_load, mu), mu * rear_load, 1e-6);
    // beta_dot_max: a sideslip of beta_max removed in one sideslip time constant m*vx/(Cf + Cr).
    EXPECT_NEAR(beta_max / (1.0 / c.beta_dot_coefficient_s), p.mass_kg * 22.2 / (2 * c_axle), 1e-9);
  }
  // The paper's car on a dry road: a boundary near the paper's (6 deg, 0.4 rad/s), not equal to it.
  const PhasePlaneCoefficients dry = VehiclePhasePlane(p, 1.0, 80.0 / 3.6);
  EXPECT_NEAR(1.0 / dry.beta_coefficient / kDegToRad, 8.9, 0.1);
  EXPECT_NEAR(1.0 / dry.beta_dot_coefficient_s, 0.88, 0.01);
}

// The default (the standards tune) on the shipped paper scenarios, whose plant is the paper's
// perturbed one, with its friction estimated: the standards problem's sideslip limits (0.08 and
// 0.075 rad), and no spin when the road turns to ice mid-turn (15 deg). Measured 0.047, 0.058 and
// 0.227 rad; the uncontrolled car spins in all three.
TEST(MsmcDefault, KeepsThePaperScenariosSideslipLimitsWithoutReadingTheRoadsFriction) {
  const ControllerSpec spec =
      LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_default.json");
  ASSERT_EQ(spec.msmc.friction.source, FrictionSource::kEstimated);
  ASSERT_FALSE(spec.msmc.use_true_beta);
  SimulationOptions o;
  o.actuator_limits = spec.limits;
  const struct {
    const char* scenario;
    double limit_rad;
  } cases[] = {
      {"jturn_slippery", 0.08}, {"dlc_gravel", 0.075}, {"jturn_ice_entry", 15 * kDegToRad}};
  for (const auto& c : cases) {
    const auto ctl = MakeController(spec);
    const SimulationResult r = Simulate(Shipped(c.scenario), ctl.get(), o);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << c.scenario;
    EXPECT_FALSE(r.metrics.spun) << c.scenario;
    EXPECT_LT(r.metrics.peak_abs_beta_rad, c.limit_rad) << c.scenario;
    const auto none = MakeController(LoadControllerSpec("none"));
    EXPECT_TRUE(Simulate(Shipped(c.scenario), none.get(), o).metrics.spun) << c.scenario;
  }
}

// The default keeps jturn_ice_entry from spinning only because its friction estimate reads low on
// the dry part: told the true friction, it spins. msmc_reserve's friction-drop reserve keeps the
// car catchable either way, and below the default's sideslip with the estimate.
TEST(MsmcReserve, KeepsTheIceEntryCatchableWithTheTrueFrictionWhereTheDefaultSpins) {
  const auto peak = [](const std::string& file, bool true_friction) {
    ControllerSpec spec = LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/" + file);
    if (true_friction) spec.msmc.friction.source = FrictionSource::kTrue;
    SimulationOptions o;
    o.actuator_limits = spec.limits;
    const auto ctl = MakeController(spec);
    return Simulate(Shipped("jturn_ice_entry"), ctl.get(), o).metrics.peak_abs_beta_rad;
  };
  const double spin = 15 * kDegToRad;
  EXPECT_GT(peak("msmc_default.json", true), spin);
  EXPECT_LT(peak("msmc_default.json", false), spin);
  EXPECT_LT(peak("msmc_reserve.json", true), 0.22);
  EXPECT_LT(peak("msmc_reserve.json", false), peak("msmc_default.json", false) - 0.02);
}

// The first issue's acceptance 1 and 2, with the paper-tuned MSMC and the observer's beta.
TEST(MsmcPaperTuned, KeepsTheJTurnOnTheSlipperyRoadWithinTheAcceptanceFigures) {
  const ControllerSpec spec =
      LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_paper_tuned.json");
  ASSERT_FALSE(spec.msmc.use_true_beta);
  SimulationOptions o;
  o.actuator_limits = spec.limits;
  const auto ctl = MakeController(spec);
  const SimulationResult r = Simulate(Shipped("jturn_slippery"), ctl.get(), o);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_FALSE(r.metrics.spun);
  EXPECT_LE(r.metrics.peak_abs_beta_rad, 0.09);
  EXPECT_LE(r.metrics.yaw_rate_rms_error_radps, 0.02);
  const auto dlc = MakeController(spec);
  const SimulationResult g = Simulate(Shipped("dlc_gravel"), dlc.get(), o);
  EXPECT_LE(g.metrics.peak_abs_beta_rad, 0.10);
}

}  // namespace
}  // namespace yawlab
