// The LQ preview driver (validation/lq_preview_driver.h): its gains, and the driver on a straight
// path, a bend and a circle with the simulated paper car.
#include "validation/lq_preview_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

Scenario Base(double speed_mps, double duration_s) {
  Scenario s =
      LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
  s.steering = SteeringProfile();
  s.initial_speed_mps = speed_mps;
  s.duration_s = duration_s;
  return s;
}

// `controller` ("none" or a shipped controller's name) driven along `path` by the LQ preview
// driver at `speed_mps` for `duration_s`; *offset_m gets the driver's last CG offset.
SimulationResult DriveAlong(const Path& path, const char* controller, double speed_mps,
                            double duration_s, double* offset_m) {
  const ControllerSpec spec = LoadControllerSpec(std::string(controller) == "none"
                                                     ? std::string("none")
                                                     : std::string(YAWLAB_DATA_DIR) +
                                                           "/controllers/" + controller + ".json");
  const std::unique_ptr<Controller> c = MakeController(spec);
  LqPreviewDriver driver(path);
  SimulationOptions options;
  options.driver = &driver;
  options.actuator_limits = spec.limits;
  SimulationResult r = Simulate(Base(speed_mps, duration_s), c.get(), options);
  *offset_m = driver.last_cg_offset_m();
  return r;
}

// The preview gains steer into a bend ahead (a right-hand curvature, positive, asks for positive
// steer: the gains are negative) and fade along the preview: the far path matters less. 45 m/s
// is beyond the oversteering car model's critical speed (about 33 m/s), where it is unstable
// without a driver: the design still converges, with a lateral gain near that at 35 m/s.
TEST(LqPreviewDriver, ThePreviewGainsSteerIntoTheBendAndFade) {
  const VehicleParamsd car;
  const double lateral_at_35 = DesignLqPreview(car, 35.0, LqPreviewDriverConfig()).feedback[2];
  EXPECT_NEAR(DesignLqPreview(car, 45.0, LqPreviewDriverConfig()).feedback[2], lateral_at_35,
              0.1 * lateral_at_35);
  for (double speed : {10.0, 20.0, 35.0, 45.0}) {
    LqPreviewDriverConfig config;
    config.preview_time_s = 6.0;
    const LqPreviewGains g = DesignLqPreview(car, speed, config);
    ASSERT_EQ(g.feedback.size(), 5u);
    EXPECT_GT(g.feedback[2], 0.0) << speed;  // right of the path: steer left
    const double sum = std::accumulate(g.preview.begin(), g.preview.end(), 0.0);
    EXPECT_LT(sum, 0.0) << speed;
    double largest = 0.0;
    for (double h : g.preview) largest = std::max(largest, std::abs(h));
    EXPECT_LT(std::abs(g.preview.back()), 1e-3 * largest) << speed;
  }
  EXPECT_THROW(DesignLqPreview(car, 0.0, LqPreviewDriverConfig()), std::invalid_argument);
}

// From 0.1 m off a straight path (the driver is designed on the linear car, and the errors it meets
// in a lane change are centimetres), the uncontrolled car settles on it. Bounds: overshoot below
// 20 % of the offset (measured: 5, 13 and 15 % at 10, 20 and 30 m/s), within 2 % of it and
// 0.002 rad of heading after 6 s.
TEST(LqPreviewDriver, SettlesOnAStraightPathFromAnOffset) {
  constexpr double kOffset = 0.1;
  for (double speed : {10.0, 20.0, 30.0}) {
    Scenario s = Base(speed, 6.0);
    LqPreviewDriver driver(Path({-10.0, 1000.0}, {kOffset, kOffset}));
    SimulationOptions options;
    options.driver = &driver;
    const SimulationResult r = Simulate(s, nullptr, options);
    ASSERT_EQ(r.status, RunStatus::kCompleted);
    double overshoot = 0.0;
    for (const TraceRow& row : r.trace) overshoot = std::max(overshoot, row.y_m - kOffset);
    EXPECT_LT(overshoot, 0.2 * kOffset) << speed;
    EXPECT_NEAR(r.trace.back().y_m, kOffset, 0.02 * kOffset) << speed;
    EXPECT_NEAR(r.trace.back().psi_rad, 0.0, 0.002) << speed;
  }
}

// A right-hand arc of R = 150 m through 20 deg, between straights, at 60 km/h (ay = 1.9 m/s^2):
// the driver previews the bend and holds the uncontrolled car (an oversteering car, which its model
// knows through the roll steer) within 0.05 m of it throughout. With the paper-tuned MSMC, which
// halves the car's yaw-rate gain (its neutral-steer reference), the driver's model of the bare car
// is off and the offset grows (measured 0.058 m): bound 0.1 m.
TEST(LqPreviewDriver, FollowsABendWithinFiveCentimetres) {
  constexpr double kRadius = 150.0, kArc = 20.0 * 3.14159265358979323846 / 180.0;
  std::vector<double> x, y;
  for (double xi = -10.0; xi < 40.0; xi += 0.25) {
    x.push_back(xi);
    y.push_back(0.0);
  }
  for (double th = 0.0; th <= kArc; th += 0.25 / kRadius) {
    x.push_back(40.0 + kRadius * std::sin(th));
    y.push_back(kRadius * (1.0 - std::cos(th)));
  }
  const double x_end = x.back(), y_end = y.back();
  for (double d = 0.25; d < 200.0; d += 0.25) {
    x.push_back(x_end + d * std::cos(kArc));
    y.push_back(y_end + d * std::sin(kArc));
  }
  const Path path(x, y);
  for (const char* name : {"none", "msmc_paper_tuned"}) {
    double offset_m = 0.0;
    const SimulationResult r = DriveAlong(path, name, 60.0 / 3.6, 9.0, &offset_m);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << name;
    double worst = 0.0, peak_ay = 0.0;
    for (const TraceRow& row : r.trace) {
      worst = std::max(worst, std::abs(path.Project(row.x_m, row.y_m).offset_m));
      peak_ay = std::max(peak_ay, row.ay_mps2);
    }
    EXPECT_LT(worst, std::string(name) == "none" ? 0.05 : 0.1) << name;
    EXPECT_GT(peak_ay, 1.5) << name;  // it did take the bend
  }
}

// R = 100 m at 60 km/h (ay = 2.8 m/s^2), the whole circle after a 30 m lead-in (the driver works
// in path coordinates, whatever the path's direction): over the last 5 s of 20 s the uncontrolled
// car's CG stays within 0.03 m of the circle (the preview driver, with its Ackermann-only
// feed-forward, settles 0.31 m inside it). With the paper-tuned MSMC the driver's model is off as
// in the bend, and the tracker has no integral action: measured 0.081 m, bound 0.1 m.
TEST(LqPreviewDriver, HoldsAConstantRadiusWithinThreeCentimetres) {
  constexpr double kRadius = 100.0;
  std::vector<double> x, y;
  for (double xi = 0.0; xi < 30.0; xi += 0.25) {
    x.push_back(xi);
    y.push_back(0.0);
  }
  for (double th = 0.0; th <= 1.9 * 3.14159265358979323846; th += 0.25 / kRadius) {
    x.push_back(30.0 + kRadius * std::sin(th));
    y.push_back(kRadius * (1.0 - std::cos(th)));
  }
  const Path path(x, y);
  for (const char* name : {"none", "msmc_paper_tuned"}) {
    double offset_m = 0.0;
    const SimulationResult r = DriveAlong(path, name, 60.0 / 3.6, 20.0, &offset_m);
    ASSERT_EQ(r.status, RunStatus::kCompleted) << name;
    double worst = 0.0;
    for (const TraceRow& row : r.trace) {
      if (row.t_s < 15.0) continue;
      worst = std::max(worst, std::abs(std::hypot(row.x_m - 30.0, row.y_m - kRadius) - kRadius));
    }
    const double bound = std::string(name) == "none" ? 0.03 : 0.1;
    EXPECT_LT(worst, bound) << name;
    EXPECT_NEAR(offset_m, 0.0, bound) << name;
  }
}

}  // namespace
}  // namespace yawlab
