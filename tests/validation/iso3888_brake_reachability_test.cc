// What brakes alone can reach in ISO 3888-1 on mu 0.6 (docs/tuning-to-standards.md, "Where ISO
// 3888-1 on mu 0.6 fails"): a physical fact about the harness, not about a controller. With the
// suite's driver (the LQ preview driver on the smoothest line, speed held) the bare car passes 79
// km/h and not 80. A schedule of brake torques in time, found by a local search that maximises the
// body's smallest clearance to the gates, makes the same driver and car pass at 84 km/h: the +5
// km/h that issue 9 asks of a controller there is within what the brakes can physically give.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlopt.hpp>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/io/scenario_io.h"
#include "validation/iso3888.h"

namespace yawlab {
namespace {

// Knots of a signed front brake torque, evenly spaced over [kStartS, kEndS] and joined linearly
// (0 before, the last knot after): > 0 brakes the right-hand wheels (a yaw moment to the right),
// < 0 the left-hand ones; the rear wheel of that side gets half the front's torque.
constexpr double kStartS = 1.0, kEndS = 7.5, kMaxTorqueNm = 2000.0;
constexpr int kKnots = 17;

class BrakeSchedule final : public Controller {
 public:
  explicit BrakeSchedule(std::vector<double> knots) : knots_(std::move(knots)) {}
  std::string Name() const override { return "brake_schedule"; }
  void Reset(const VehicleParamsd&) override {}
  ActuatorCommand Step(const Measurement& m, double, ControllerDiagnostics*) override {
    ActuatorCommand c;
    const double u = std::clamp((m.t_s - kStartS) / (kEndS - kStartS), 0.0, 1.0) * (kKnots - 1);
    const int i = std::min(static_cast<int>(u), kKnots - 2);
    const double t = m.t_s < kStartS ? 0.0 : knots_[i] + (u - i) * (knots_[i + 1] - knots_[i]);
    const double torque = std::min(std::abs(t), kMaxTorqueNm);
    c.brake_torque_Nm[t > 0 ? kFr : kFl] = torque;
    c.brake_torque_Nm[t > 0 ? kRr : kRl] = 0.5 * torque;
    return c;
  }

 private:
  std::vector<double> knots_;
};

ControllerType BrakeScheduleType() {
  ControllerType t;
  t.read = [](JsonObjectReader&, ControllerSpec*) {};
  t.make = [](const ControllerSpec& spec) -> std::unique_ptr<Controller> {
    return std::make_unique<BrakeSchedule>(spec.settings.at("knots").get<std::vector<double>>());
  };
  return t;
}
const ControllerTypeRegistration kBrakeSchedule("brake_schedule_probe", BrakeScheduleType());

struct Case {
  Scenario base;
  LaneChangeConfig config;  // the suite's: the LQ preview driver on the smoothest line
};

Case MuPoint6() {
  Case c;
  c.base = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
  c.base.friction = FrictionMap();
  c.base.friction.mu = 0.6;
  return c;
}

ControllerSpec Schedule(const std::vector<double>& knots) {
  ControllerSpec spec;
  spec.type = spec.name = "brake_schedule_probe";
  spec.settings["knots"] = knots;
  return spec;
}

// The smallest distance of a body corner inside a gate's boundaries over the run (m; < 0: beyond
// one), 1 m less if the car did not pass the end or spun.
double Clearance(const LaneChangeRun& run) {
  const bool completed = run.cones.reached_end && !run.spun_before_end;
  return run.cones.min_clearance_m - (completed ? 0.0 : 1.0);
}

LaneChangeRun RunAt(const Case& c, const std::vector<double>& knots, double speed_kmh) {
  return RunLaneChange(c.base, Schedule(knots), Iso3888Part::kDoubleLaneChange, speed_kmh, c.config,
                       /*keep_trace=*/true);
}

TEST(Iso3888BrakeReachability, BrakesAloneLetTheSuitesDriverPassMuPoint6At84KmH) {
  Case c = MuPoint6();
  const std::vector<double> none(kKnots, 0.0);
  // The bare car's figures under this driver: 79 km/h passes, 80 and 84 do not.
  EXPECT_TRUE(RunAt(c, none, 79.0).passed);
  EXPECT_FALSE(RunAt(c, none, 80.0).passed);
  const LaneChangeRun bare = RunAt(c, none, 84.0);
  ASSERT_FALSE(bare.passed);
  EXPECT_GT(bare.cones.cones_hit, 5);

  // BOBYQA from no braking, stopped once the body clears every gate by 10 mm.
  std::vector<double> knots = none;
  nlopt::opt opt(nlopt::LN_BOBYQA, kKnots);
  opt.set_lower_bounds(std::vector<double>(kKnots, -kMaxTorqueNm));
  opt.set_upper_bounds(std::vector<double>(kKnots, kMaxTorqueNm));
  opt.set_initial_step(std::vector<double>(kKnots, 500.0));
  opt.set_stopval(0.010);
  opt.set_maxeval(1500);
  opt.set_max_objective(
      [](const std::vector<double>& x, std::vector<double>&, void* data) {
        const Case& cc = *static_cast<const Case*>(data);
        return Clearance(RunAt(cc, x, 84.0));
      },
      &c);
  double best = 0.0;
  try {
    opt.optimize(knots, best);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "the search stopped: " << e.what();
  }

  // The harness's own verdict on the schedule found: every cone standing, the end passed, no spin.
  const LaneChangeRun braked = RunAt(c, knots, 84.0);
  EXPECT_TRUE(braked.passed) << "cones hit " << braked.cones.cones_hit;
  EXPECT_GE(Clearance(braked), 0.010);
  EXPECT_EQ(braked.status, RunStatus::kCompleted);
  // Modest brakes: the largest torque is well inside the actuator, and the speed holder keeps the
  // entry speed (the run is at 84 km/h, not slowed into a pass).
  double largest = 0.0;
  for (const TraceRow& row : braked.trace) {
    for (double t : row.brake_Nm) largest = std::max(largest, t);
  }
  EXPECT_GT(largest, 100.0);
  EXPECT_LT(largest, 1500.0);
  std::printf(
      "schedule after %d evaluations: clearance %.4f m (bare car %.4f m), largest brake "
      "torque %.0f N*m, exit speed %.1f km/h\n",
      opt.get_numevals(), Clearance(braked), Clearance(bare), largest, braked.exit_speed_kmh);
  EXPECT_NEAR(braked.measured_entry_speed_kmh, 84.0, 0.5);
  EXPECT_GT(braked.exit_speed_kmh, 80.0);
}

}  // namespace
}  // namespace yawlab
