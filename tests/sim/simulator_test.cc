// The closed-loop simulation (sim/simulator.h) on the shipped scenarios: what the uncontrolled
// paper car does, integration accuracy, guards, sampling and determinism.
#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/io/run_outputs.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Scenario Shipped(const std::string& name) {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/" + name + ".json");
}

TEST(Simulator, UncontrolledJTurnOnSlipperyRoadSpinsAfterASmoothStart) {
  const SimulationResult r = Simulate(Shipped("jturn_slippery"), nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_TRUE(r.metrics.spun);
  EXPECT_GT(r.metrics.peak_abs_beta_rad, 15.0 * kDeg);
  EXPECT_LT(r.metrics.spin_time_s, 8.0);
  // The first 3 s are smooth and plausible: no jumps between 10 ms rows, lateral acceleration
  // within the friction the road offers, yaw rate rising through the steering ramp.
  double previous_r = 0.0;
  for (const TraceRow& row : r.trace) {
    if (row.t_s > 3.0) break;
    EXPECT_LT(std::abs(row.yaw_rate_radps - previous_r), 0.02) << "t = " << row.t_s;
    EXPECT_LT(std::abs(row.ay_mps2), 0.4 * 9.81 * 1.02) << "t = " << row.t_s;
    if (row.t_s > 1.0 && row.t_s < 1.5) {
      EXPECT_GT(row.yaw_rate_radps, previous_r);
    }
    EXPECT_GT(row.vx_mps, 19.0);
    previous_r = row.yaw_rate_radps;
  }
  // A right turn: positive yaw rate, the tail slides out to the left (beta < 0).
  EXPECT_GT(r.trace[200].yaw_rate_radps, 0.1);
  EXPECT_LT(r.trace[300].beta_rad, -0.1);
}

// docs/model.md, "What the paper's car does": a 150 deg steering-wheel J-turn at 20 m/s on a dry
// road (the paper's validation manoeuvre of Fig. 3) reaches about 0.55 rad of sideslip with Table
// 1's car.
TEST(Simulator, DryRoadValidationJTurnReachesAboutThirtyDegreesOfSideslip) {
  Scenario s = Shipped("jturn_slippery");
  s.plant_factors.clear();
  s.initial_speed_mps = 20.0;
  s.friction.mu = 0.9;
  s.steering.amplitude_deg = 150.0;
  const SimulationResult r = Simulate(s, nullptr);
  EXPECT_NEAR(r.metrics.peak_abs_beta_rad, 0.55, 0.05);
  EXPECT_GT(r.metrics.peak_abs_ay_mps2, 7.0);
}

// RK4 at the default 1 ms against a 10x smaller step over the whole 8 s run, spin included.
// Measured: 7e-11 rad/s and 5e-11 rad; the bound 1e-8 is a millionth of the signals.
TEST(Simulator, DefaultStepMatchesATenTimesSmallerStep) {
  Scenario coarse = Shipped("jturn_slippery");
  Scenario fine = coarse;
  fine.dt_s = coarse.dt_s / 10.0;
  fine.controller_dt_s = fine.dt_s;
  const SimulationResult a = Simulate(coarse, nullptr), b = Simulate(fine, nullptr);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  double max_r = 0, max_beta = 0;
  for (size_t i = 0; i < a.trace.size(); ++i) {
    ASSERT_DOUBLE_EQ(a.trace[i].t_s, b.trace[i].t_s);
    max_r = std::max(max_r, std::abs(a.trace[i].yaw_rate_radps - b.trace[i].yaw_rate_radps));
    max_beta = std::max(max_beta, std::abs(a.trace[i].beta_rad - b.trace[i].beta_rad));
  }
  EXPECT_LT(max_r, 1e-8);
  EXPECT_LT(max_beta, 1e-8);
}

TEST(Simulator, ANonFiniteStateEndsTheRunAsDivergedAndNothingNonFiniteIsRecorded) {
  Scenario s = Shipped("jturn_slippery");
  s.plant_factors["relaxation_length_m"] = std::numeric_limits<double>::quiet_NaN();
  const SimulationResult r = Simulate(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kDiverged);
  EXPECT_NE(r.message.find("diverged at t = 0.0000 s"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("fs_fl_N"), std::string::npos) << r.message;
  EXPECT_EQ(TraceCsv(r).find("nan"), std::string::npos);
  EXPECT_TRUE(std::isfinite(r.metrics.peak_abs_beta_rad));
}

TEST(Simulator, BrakingToAStandstillEndsTheRunAsStopped) {
  Scenario s = Shipped("jturn_slippery");
  s.steering.amplitude_deg = 0.0;
  s.initial_speed_mps = 10.0;
  s.drive_torque_Nm = -1500.0;  // a negative drive torque on every wheel: hard braking
  s.duration_s = 20.0;
  const SimulationResult r = Simulate(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kStopped);
  EXPECT_LT(r.end_time_s, 6.0);
  EXPECT_NE(r.message.find("stopped at t ="), std::string::npos);
  EXPECT_LT(std::hypot(r.final_state[kVx], r.final_state[kVy]), 1.0);
  const std::string csv = TraceCsv(r);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_EQ(csv.find("inf"), std::string::npos);
  // Locked wheels slide the car to rest on mu = 0.4: about mu*g of deceleration.
  EXPECT_NEAR(10.0 / r.end_time_s, 0.4 * 9.81, 0.6);
}

// The uncontrolled car in a 270 deg sine with dwell at 80 km/h (the FMVSS 126 base scenario)
// spins in the reversed direction and slides on sideways: its body vx drops below 1 m/s while it
// still moves at several m/s, so a guard on vx alone called it `stopped` and the 90 deg spin stop
// never fired. On total speed it must end `spun`, still moving, beyond 90 deg.
TEST(Simulator, ACarSlidingSidewaysAtSpeedEndsSpunNotStopped) {
  Scenario s =
      LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
  s.steering.amplitude_deg = 270.0;
  s.duration_s = 8.0;
  const SimulationResult r = Simulate(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kSpun) << r.message;
  EXPECT_NE(r.message.find("spun at t ="), std::string::npos) << r.message;
  const double vx = r.final_state[kVx], vy = r.final_state[kVy];
  EXPECT_GE(std::hypot(vx, vy), 1.0);
  EXPECT_GT(std::abs(std::atan2(vy, vx)), 90.0 * kDeg);
  // Before the end the body vx fell below 1 m/s with the car still sliding at over 5 m/s: the
  // instant the old guard stopped the run.
  bool slid_sideways = false;
  for (const TraceRow& row : r.trace) {
    if (row.vx_mps < 1.0 && std::hypot(row.vx_mps, row.vy_mps) > 5.0) slid_sideways = true;
  }
  EXPECT_TRUE(slid_sideways);
  EXPECT_TRUE(r.metrics.spun);
}

// A car reversing at 3 m/s (vx < 0: |beta| = 180 deg) is moving, so the spin guard, tested first
// above the stop speed, ends the run at once as `spun`, not `stopped`.
TEST(Simulator, ACarGoingBackwardsAboveTheStopSpeedIsSpun) {
  Scenario s = Shipped("jturn_slippery");
  s.steering.amplitude_deg = 0.0;
  s.initial_speed_mps = -3.0;
  s.duration_s = 1.0;
  const SimulationResult r = Simulate(s, nullptr);
  EXPECT_EQ(r.status, RunStatus::kSpun) << r.message;
  EXPECT_LT(r.end_time_s, 0.01);
}

// A controller that records when it is called and asks for a constant right-rear brake.
class RecordingController final : public Controller {
 public:
  std::string Name() const override { return "recorder"; }
  void Reset(const VehicleParamsd&) override { times.clear(); }
  ActuatorCommand Step(const Measurement& m, double dt_s, ControllerDiagnostics* d) override {
    times.push_back(m.t_s);
    last_dt = dt_s;
    d->mz_cmd_Nm = 123.0;
    ActuatorCommand c;
    c.brake_torque_Nm[kRr] = 5000.0;  // beyond the actuator's 2000 N*m
    return c;
  }
  std::vector<double> times;
  double last_dt = 0;
};

TEST(Simulator, ControllerRunsAtItsSampleTimeAndActuatorsLimitRangeAndRate) {
  Scenario s = Shipped("jturn_slippery");
  s.controller_dt_s = 0.01;
  s.duration_s = 1.0;
  RecordingController c;
  const SimulationResult r = Simulate(s, &c);
  ASSERT_EQ(c.times.size(), 101u);
  EXPECT_NEAR(c.times[1] - c.times[0], 0.01, 1e-12);
  EXPECT_NEAR(c.last_dt, 0.01, 1e-12);
  // Rate limit 20 kN*m/s: 200 N*m per 10 ms sample, then the 2000 N*m range limit.
  EXPECT_NEAR(r.trace[0].brake_Nm[kRr], 200.0, 1e-9);
  EXPECT_NEAR(r.trace[1].brake_Nm[kRr], 400.0, 1e-9);
  EXPECT_NEAR(r.trace.back().brake_Nm[kRr], 2000.0, 1e-9);
  EXPECT_EQ(r.trace.back().brake_Nm[kRl], 0.0);
  EXPECT_DOUBLE_EQ(r.trace[5].mz_cmd_Nm, 123.0);
  EXPECT_GT(r.metrics.brake_effort_Nms, 1000.0);
  EXPECT_GT(r.final_state[kR], 0.0);  // braking the right rear wheel yaws the car right
}

// The right rear wheel braked with 2000 N*m on mu = 0.4 (the road can take about 0.4 * 3.5 kN *
// 0.3 m, some 400 N*m, at that wheel): it locks within the brake's 0.1 s ramp, stops at zero
// speed instead of spinning backwards, and the metrics time the lock; the free wheels never lock.
TEST(Simulator, AWheelBrakedBeyondTheRoadsGripLocksStopsAtZeroSpeedAndIsTimed) {
  Scenario s = Shipped("jturn_slippery");
  s.steering.amplitude_deg = 0.0;
  s.duration_s = 3.0;
  RecordingController c;
  const SimulationResult r = Simulate(s, &c);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.message;
  for (const TraceRow& p : r.trace) {
    ASSERT_GE(p.omega_radps[kRr], 0.0) << "t = " << p.t_s;
    for (int w : {kFl, kFr, kRl}) ASSERT_GT(p.slip_ratio[w], -0.95) << "t = " << p.t_s;
  }
  EXPECT_EQ(r.trace.back().omega_radps[kRr], 0.0);
  EXPECT_LE(r.trace.back().slip_ratio[kRr], -0.95);
  EXPECT_GT(r.metrics.longest_wheel_lock_s, 2.5);
  EXPECT_LE(r.metrics.longest_wheel_lock_s, 3.0);
}

TEST(Simulator, TraceHasTheInterfaceColumnsAndRunsAreBitReproducible) {
  const Scenario s = Shipped("dlc_gravel");
  const std::string a = TraceCsv(Simulate(s, nullptr));
  const std::string b = TraceCsv(Simulate(s, nullptr));
  EXPECT_EQ(a, b);
  const std::string header = a.substr(0, a.find('\n'));
  for (const char* column : {"t_s",
                             "steer_sw_deg",
                             "delta_rw_rad",
                             "vx_mps",
                             "vy_mps",
                             "yaw_rate_radps",
                             "ax_mps2",
                             "ay_mps2",
                             "beta_rad",
                             "roll_rad",
                             "omega_fl_radps",
                             "omega_fr_radps",
                             "omega_rl_radps",
                             "omega_rr_radps",
                             "brake_fl_Nm",
                             "brake_fr_Nm",
                             "brake_rl_Nm",
                             "brake_rr_Nm",
                             "afs_rad",
                             "mz_cmd_Nm",
                             "yaw_rate_ref_radps",
                             "beta_ref_rad",
                             "beta_bound_rad",
                             "chi",
                             "rho",
                             "mu",
                             "x_m",
                             "y_m",
                             "psi_rad"}) {
    EXPECT_NE(("," + header + ",").find("," + std::string(column) + ","), std::string::npos)
        << column;
  }
}

TEST(Simulator, UncontrolledDoubleLaneChangeOnGravelLeavesTheSideslipBound) {
  const SimulationResult r = Simulate(Shipped("dlc_gravel"), nullptr);
  EXPECT_EQ(r.status, RunStatus::kCompleted);
  EXPECT_GT(r.metrics.peak_abs_beta_rad, 0.3);
}

TEST(Simulator, IceEntryChangesFrictionAtThreeSeconds) {
  const SimulationResult r = Simulate(Shipped("jturn_ice_entry"), nullptr);
  for (const TraceRow& row : r.trace) {
    EXPECT_DOUBLE_EQ(row.mu, row.t_s < 3.0 ? 0.9 : 0.2) << row.t_s;
  }
}

}  // namespace
}  // namespace yawlab
