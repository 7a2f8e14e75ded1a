// The closed-loop drivers (validation/driver_model.h): path projection and curvature, the speed
// holder, and the preview driver on a straight and on a constant-radius path with the simulated
// paper car (uncontrolled and with the default MSMC).
#include "validation/driver_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

constexpr double kPi = 3.14159265358979323846;

Scenario Base() {
  Scenario s =
      LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
  s.steering = SteeringProfile();
  return s;
}

// A straight lead-in of 30 m along x, then a right-hand circle of radius R (SAE: toward +y).
Path LeadInAndCircle(double radius_m) {
  std::vector<double> x, y;
  for (double xi = 0.0; xi < 30.0; xi += 0.25) {
    x.push_back(xi);
    y.push_back(0.0);
  }
  for (double th = 0.0; th <= 1.9 * kPi; th += 0.25 / radius_m) {
    x.push_back(30.0 + radius_m * std::sin(th));
    y.push_back(radius_m * (1.0 - std::cos(th)));
  }
  return Path(std::move(x), std::move(y));
}

TEST(Path, ProjectionGivesStationAndSignedOffset) {
  const Path p({0.0, 10.0, 20.0}, {0.0, 0.0, 10.0});
  Path::Projection q = p.Project(5.0, 2.0);
  EXPECT_NEAR(q.station_m, 5.0, 1e-12);
  EXPECT_NEAR(q.offset_m, 2.0, 1e-12);  // +y is to the right of +x (SAE)
  q = p.Project(5.0, -1.5);
  EXPECT_NEAR(q.offset_m, -1.5, 1e-12);
  // Beyond the ends the end segments extend.
  q = p.Project(-4.0, 1.0);
  EXPECT_NEAR(q.station_m, -4.0, 1e-12);
  EXPECT_NEAR(q.offset_m, 1.0, 1e-12);
  q = p.Project(30.0, 20.0);
  EXPECT_NEAR(q.station_m, 10.0 + std::sqrt(800.0), 1e-9);
  EXPECT_NEAR(q.offset_m, 0.0, 1e-9);
  // A hint gives the same answer as the full search.
  const Path c = LeadInAndCircle(50.0);
  const Path::Projection full = c.Project(60.0, 20.0);
  const Path::Projection hinted = c.Project(60.0, 20.0, full.segment + 30);
  EXPECT_NEAR(full.station_m, hinted.station_m, 1e-9);
  EXPECT_NEAR(full.offset_m, hinted.offset_m, 1e-9);
  EXPECT_THROW(Path({0.0}, {0.0}), std::invalid_argument);
  EXPECT_THROW(Path({0.0, 0.0}, {1.0, 1.0}), std::invalid_argument);
}

TEST(Path, CurvatureOfACircleAndOfAStraight) {
  const Path c = LeadInAndCircle(80.0);
  EXPECT_NEAR(c.CurvatureAt(30.0 + 50.0), 1.0 / 80.0, 1e-5);  // turning right: positive
  EXPECT_NEAR(c.CurvatureAt(10.0), 0.0, 1e-12);
  EXPECT_NEAR(c.HeadingAtStation(30.0 + 80.0 * kPi / 2.0 + 1.0), kPi / 2.0, 0.02);
}

TEST(SpeedHolder, HoldsEightyKilometresPerHourOnAStraight) {
  Scenario s = Base();
  s.duration_s = 10.0;
  ProfileDriver driver;
  SimulationOptions options;
  options.driver = &driver;
  const SimulationResult r = Simulate(s, nullptr, options);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  for (const TraceRow& row : r.trace) EXPECT_NEAR(row.vx_mps * 3.6, 80.0, 0.1) << row.t_s;
  // Coasting, the same car loses speed to drag.
  const SimulationResult coast = Simulate(s, nullptr);
  EXPECT_LT(coast.final_state[kVx] * 3.6, 79.0);
}

double CircleOffset(const TraceRow& row, double radius_m) {
  // Positive when the CG is inside the circle (centre at (30, R)).
  return radius_m - std::hypot(row.x_m - 30.0, row.y_m - radius_m);
}

TEST(PreviewDriver, FollowsAStraightPathFromAnOffset) {
  for (double speed : {10.0, 20.0}) {
    Scenario s = Base();
    s.initial_speed_mps = speed;
    s.duration_s = 12.0;
    PreviewDriver driver(Path({0.0, 1000.0}, {1.0, 1.0}));  // 1 m to the right of the start
    SimulationOptions options;
    options.driver = &driver;
    const SimulationResult r = Simulate(s, nullptr, options);
    ASSERT_EQ(r.status, RunStatus::kCompleted);
    double max_overshoot = 0.0;
    for (const TraceRow& row : r.trace) max_overshoot = std::max(max_overshoot, row.y_m - 1.0);
    EXPECT_LT(max_overshoot, 0.02) << speed;  // well damped (a long preview: slow, no overshoot)
    // Bound: the offset is below 0.01 m after 12 s.
    EXPECT_NEAR(r.trace.back().y_m, 1.0, 0.01) << speed;
    EXPECT_NEAR(driver.last_cg_offset_m(), 0.0, 0.01) << speed;
    EXPECT_NEAR(r.trace.back().psi_rad, 0.0, 0.002) << speed;
  }
}

// R = 100 m at 60 km/h (ay = 2.8 m/s^2), steady offset over the last 5 s of 20 s. With the
// Ackermann-only feed-forward the uncontrolled paper car, which oversteers (U = -1.3 deg/g),
// settles inside the circle by about L_p^2 / 2 times the curvature it gets in excess: bound
// 0.35 m (measured 0.31 m). The paper-tuned MSMC makes the car steer like its neutral reference:
// bound 0.05 m. Given the car's own gradient in the feed-forward, the uncontrolled car stays
// within 0.05 m too.
TEST(PreviewDriver, FollowsAConstantRadiusPathWithASmallSteadyOffset) {
  struct Case {
    const char* controller;
    double understeer_rad_per_mps2;
    double bound_m;
  };
  const double u_none = -1.31 / (180.0 / kPi) / 9.81;  // ISO 4138 of the uncontrolled car
  for (const Case& k :
       {Case{"none", 0.0, 0.35}, Case{"msmc_paper_tuned", 0.0, 0.05}, Case{"none", u_none, 0.05}}) {
    Scenario s = Base();
    s.initial_speed_mps = 60.0 / 3.6;
    s.duration_s = 20.0;
    const ControllerSpec spec = LoadControllerSpec(
        std::string(k.controller) == "none"
            ? std::string("none")
            : std::string(YAWLAB_DATA_DIR) + "/controllers/" + k.controller + ".json");
    const std::unique_ptr<Controller> c = MakeController(spec);
    PreviewDriverConfig config;
    config.understeer_feedforward_rad_per_mps2 = k.understeer_rad_per_mps2;
    PreviewDriver driver(LeadInAndCircle(100.0), config);
    SimulationOptions options;
    options.driver = &driver;
    options.actuator_limits = spec.limits;
    const SimulationResult r = Simulate(s, c.get(), options);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << k.controller;
    double worst = 0.0;
    for (const TraceRow& row : r.trace) {
      if (row.t_s < 15.0) continue;
      worst = std::max(worst, std::abs(CircleOffset(row, 100.0)));
      EXPECT_NEAR(row.vx_mps * 3.6, 60.0, 0.2);
      EXPECT_NEAR(row.ay_mps2, (60.0 / 3.6) * (60.0 / 3.6) / 100.0, 0.2);
    }
    EXPECT_LT(worst, k.bound_m) << k.controller << " " << k.understeer_rad_per_mps2;
    if (k.bound_m > 0.1) {
      EXPECT_GT(worst, 0.2);  // the offset the formula predicts is really there
    }
  }
}

TEST(PreviewDriver, CoastsFromTheGivenPosition) {
  Scenario s = Base();
  s.duration_s = 6.0;
  PreviewDriverConfig config;
  config.coast_from_x_m = 50.0;
  PreviewDriver driver(Path({0.0, 1000.0}, {0.0, 0.0}), config);
  SimulationOptions options;
  options.driver = &driver;
  const SimulationResult r = Simulate(s, nullptr, options);
  double v_at_50 = 0.0;
  for (const TraceRow& row : r.trace) {
    if (row.x_m < 50.0) v_at_50 = row.vx_mps;
  }
  EXPECT_NEAR(v_at_50 * 3.6, 80.0, 0.1);
  EXPECT_LT(r.final_state[kVx], v_at_50 - 0.2);
}

}  // namespace
}  // namespace yawlab
