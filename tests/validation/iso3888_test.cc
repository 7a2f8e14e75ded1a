// ISO 3888-1/-2 (validation/iso3888.h): track dimensions for a given vehicle width under both
// lane-offset conventions, cone placement, the corner-based cone check on synthetic traces, the
// driver's line, and the two procedures (speed held / coasting) on the simulated car.
#include "validation/iso3888.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sim/io/scenario_io.h"

namespace yawlab {
namespace {

Scenario Base() {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
}

// W = 1.8 m. ISO 3888-1: lane widths 1.1 W + 0.25 = 2.23, 1.2 W + 0.25 = 2.41, 1.3 W + 0.25 = 2.59;
// sections 15, 30, 25, 25, 15, 15 m (125 m).
TEST(Iso3888Track, DoubleLaneChangeDimensionsForAGivenWidth) {
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, 1.8, 10.0);
  ASSERT_EQ(t.sections.size(), 6u);
  const double lengths[] = {15, 30, 25, 25, 15, 15};
  const bool gated[] = {true, false, true, false, true, true};
  double x = 10.0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t.sections[i].number, i + 1);
    EXPECT_DOUBLE_EQ(t.sections[i].start_x_m, x);
    EXPECT_DOUBLE_EQ(t.sections[i].length_m, lengths[i]);
    EXPECT_EQ(t.sections[i].gated, gated[i]);
    x += lengths[i];
  }
  EXPECT_DOUBLE_EQ(t.end_x_m(), 135.0);
  EXPECT_NEAR(t.sections[0].width_m(), 2.23, 1e-12);
  EXPECT_NEAR(t.sections[2].width_m(), 2.41, 1e-12);
  EXPECT_NEAR(t.sections[4].width_m(), 2.59, 1e-12);
  EXPECT_NEAR(t.sections[5].width_m(), 2.59, 1e-12);
  // Lane 1 centred on the entry line; default convention: 3.5 m between the right-hand
  // boundaries of lanes 1 and 3 (to the left: negative y); lanes 5-6 on lane 1's right boundary.
  EXPECT_NEAR(t.sections[0].centre_y_m(), 0.0, 1e-12);
  EXPECT_NEAR(t.sections[0].right_y_m - t.sections[2].right_y_m, 3.5, 1e-12);
  EXPECT_NEAR(t.sections[4].right_y_m, t.sections[0].right_y_m, 1e-12);
  EXPECT_NEAR(t.sections[2].centre_y_m(), 1.115 - 3.5 - 1.205, 1e-12);
  // Centreline convention: 3.5 m between the centres, lanes 5-6 centred on lane 1.
  const Track c = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, 1.8, 10.0,
                                   LaneOffsetConvention::kCentrelines);
  EXPECT_NEAR(c.sections[2].centre_y_m(), -3.5, 1e-12);
  EXPECT_NEAR(c.sections[4].centre_y_m(), 0.0, 1e-12);
  EXPECT_NEAR(c.sections[2].width_m(), 2.41, 1e-12);
}

// ISO 3888-2, W = 1.8: widths 2.23, W + 1 = 2.8, max(1.3 W + 0.25, 3) = 3.0; sections 12, 13.5,
// 11, 12.5, 12 m (61 m); lane 3's right boundary 1 m left of lane 1's left boundary.
TEST(Iso3888Track, ObstacleAvoidanceDimensionsForAGivenWidth) {
  const Track t = MakeIso3888Track(Iso3888Part::kObstacleAvoidance, 1.8, 0.0);
  ASSERT_EQ(t.sections.size(), 5u);
  EXPECT_DOUBLE_EQ(t.end_x_m(), 61.0);
  EXPECT_DOUBLE_EQ(t.sections[2].start_x_m, 25.5);
  EXPECT_DOUBLE_EQ(t.sections[4].start_x_m, 49.0);
  EXPECT_NEAR(t.sections[0].width_m(), 2.23, 1e-12);
  EXPECT_NEAR(t.sections[2].width_m(), 2.8, 1e-12);
  EXPECT_NEAR(t.sections[4].width_m(), 3.0, 1e-12);
  EXPECT_NEAR(t.sections[0].left_y_m - t.sections[2].right_y_m, 1.0, 1e-12);
  EXPECT_NEAR(t.sections[4].right_y_m, t.sections[0].right_y_m, 1e-12);
  // A wide vehicle: 1.3 W + 0.25 exceeds 3 m.
  const Track wide = MakeIso3888Track(Iso3888Part::kObstacleAvoidance, 2.5, 0.0);
  EXPECT_NEAR(wide.sections[4].width_m(), 3.5, 1e-12);
}

TEST(Iso3888Track, ConesLineEveryGatedBoundaryAtMostThreeMetresApart) {
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, 1.63, 30.0);
  int count = 0;
  for (const TrackSection& s : t.sections) {
    if (!s.gated) continue;
    for (bool left : {true, false}) {
      std::vector<double> xs;
      for (const Cone& c : t.cones) {
        if (c.section != s.number || c.left != left) continue;
        xs.push_back(c.x_m);
        EXPECT_DOUBLE_EQ(c.y_m, left ? s.left_y_m : s.right_y_m);
        ++count;
      }
      ASSERT_GE(xs.size(), 2u);
      EXPECT_DOUBLE_EQ(xs.front(), s.start_x_m);
      EXPECT_NEAR(xs.back(), s.end_x_m(), 1e-9);
      for (size_t i = 1; i < xs.size(); ++i) EXPECT_LE(xs[i] - xs[i - 1], 3.0 + 1e-9);
    }
  }
  // 15 m -> 6 cones a side, 25 m -> 10: (6 + 10 + 6 + 6) * 2.
  EXPECT_EQ(count, 56);
  EXPECT_EQ(static_cast<int>(t.cones.size()), 56);
}

TEST(Iso3888Track, TheDriversLineRunsThroughTheLaneCentres) {
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, 1.63, 30.0);
  const DriverLine centre;
  for (const TrackSection& s : t.sections) {
    if (!s.gated) continue;
    for (double u : {0.0, 0.5, 1.0}) {
      EXPECT_NEAR(t.LineY(s.start_x_m + u * s.length_m, centre), s.centre_y_m(), 1e-12);
    }
  }
  EXPECT_NEAR(t.LineY(0.0, centre), 0.0, 1e-12);
  // Half-way through section 2 the blend is half-way between the lanes.
  EXPECT_NEAR(t.LineY(60.0, centre), 0.5 * t.sections[2].centre_y_m(), 1e-12);
  // lane_use moves lane 3's entry toward lane 1 (to the right) by that share of the slack.
  DriverLine use;
  use.lane_use = 0.5;
  const double slack = 0.5 * (t.sections[2].width_m() - 1.63);
  EXPECT_NEAR(t.LineY(t.sections[2].start_x_m, use), t.sections[2].centre_y_m() + 0.5 * slack,
              1e-12);
  const Path p = t.DriverPath(centre);
  EXPECT_NEAR(p.x_m().back(), t.end_x_m() + 60.0, 0.25);
}

std::vector<TraceRow> StraightTrace(double y_m, double speed_mps, double end_x_m) {
  std::vector<TraceRow> trace;
  for (double x = 0.0; x <= end_x_m; x += speed_mps * 0.01) {
    TraceRow row{};
    row.t_s = x / speed_mps;
    row.x_m = x;
    row.y_m = y_m;
    row.psi_rad = 0.0;
    trace.push_back(row);
  }
  return trace;
}

TEST(Iso3888Cones, ACarDrivingStraightOnHitsEveryRightConeOfTheOffsetLane) {
  const Scenario base = Base();
  const BodyGeometry body = DefaultBody(base.vehicle);
  EXPECT_NEAR(body.width_m, 1.63, 1e-12);  // paper car: track 1.33 m + 0.30 m
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, body.width_m, 30.0);
  const ConeCheck check = CheckCones(t, StraightTrace(0.0, 20.0, 200.0), base.vehicle, body);
  // Section 3 (25 m: 10 cones a side) lies 2.48 m and more to the left: its right-hand
  // boundary is crossed by the whole car; lanes 1, 5 and 6 contain it.
  EXPECT_EQ(check.cones_hit, 10);
  for (int k : check.hit_cones) {
    EXPECT_EQ(t.cones[k].section, 3);
    EXPECT_FALSE(t.cones[k].left);
  }
  EXPECT_NEAR(check.max_excess_m, 0.5 * body.width_m - t.sections[2].right_y_m, 1e-9);
  EXPECT_NEAR(check.first_hit_x_m, 75.0, 0.21);  // the front corner entering section 3
  EXPECT_TRUE(check.reached_end);
  // Shifted 0.25 m right in lane 1 the corners (0.815 m half width) stay inside its 1.022 m.
  const Track t2 = MakeIso3888Track(Iso3888Part::kObstacleAvoidance, body.width_m, 30.0);
  std::vector<TraceRow> short_trace = StraightTrace(0.2, 20.0, 30.0 + 12.0 - 4.1);
  EXPECT_EQ(CheckCones(t2, short_trace, base.vehicle, body).cones_hit, 0);
  short_trace = StraightTrace(0.25, 20.0, 30.0 + 12.0 - 4.1);
  const ConeCheck right = CheckCones(t2, short_trace, base.vehicle, body);
  EXPECT_GT(right.cones_hit, 0);
  EXPECT_NEAR(right.max_excess_m, 0.25 + 0.815 - 1.0215, 1e-9);
  EXPECT_FALSE(right.reached_end);
}

// A synthetic drive along the ISO 3888-1 centreline at 15 m/s, heading along the line, that
// brakes to rest with the CG at `stop_x_m`.
std::vector<TraceRow> CentrelineTrace(const Track& t, double stop_x_m) {
  std::vector<TraceRow> trace;
  const DriverLine line;
  double time = 0.0;
  for (double x = 0.0; x <= stop_x_m + 1e-9; x += 0.1) {
    TraceRow row{};
    row.t_s = time;
    row.x_m = x;
    row.y_m = t.LineY(x, line);
    row.psi_rad = std::atan2(t.LineY(x + 0.05, line) - t.LineY(x - 0.05, line), 0.1);
    const double speed = std::min(15.0, std::sqrt(2.0 * 8.0 * (stop_x_m - x)) + 0.5);
    row.vx_mps = speed;
    trace.push_back(row);
    time += 0.1 / speed;
  }
  return trace;
}

// ISO 3888-2 coasts: a car that clears every cone and comes to rest after the body has passed the
// track end has passed (the run's status is `stopped`); one that stops before has not, nor one
// that spun before the end, hit a cone or diverged.
TEST(Iso3888Pass, StoppingAfterTheTrackEndPassesStoppingBeforeItFails) {
  const Scenario base = Base();
  const BodyGeometry body = DefaultBody(base.vehicle);
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, body.width_m, 30.0);
  const double rear_m = base.vehicle.cg_to_rear_axle_m + body.rear_overhang_m;
  const ConeCheck after =
      CheckCones(t, CentrelineTrace(t, t.end_x_m() + rear_m + 3.0), base.vehicle, body);
  EXPECT_EQ(after.cones_hit, 0);
  ASSERT_TRUE(after.reached_end);
  EXPECT_GT(after.reached_end_t_s, 0.0);
  EXPECT_TRUE(LaneChangePassed(RunStatus::kStopped, after, false));
  EXPECT_TRUE(LaneChangePassed(RunStatus::kCompleted, after, false));
  EXPECT_TRUE(LaneChangePassed(RunStatus::kSpun, after, false));     // spun out after the end
  EXPECT_FALSE(LaneChangePassed(RunStatus::kStopped, after, true));  // spun before the end
  EXPECT_FALSE(LaneChangePassed(RunStatus::kDiverged, after, false));
  // At rest with the rear of the body 0.5 m short of the end: not through the track.
  const ConeCheck before =
      CheckCones(t, CentrelineTrace(t, t.end_x_m() + rear_m - 0.5), base.vehicle, body);
  EXPECT_EQ(before.cones_hit, 0);
  EXPECT_FALSE(before.reached_end);
  EXPECT_TRUE(std::isnan(before.reached_end_t_s));
  EXPECT_FALSE(LaneChangePassed(RunStatus::kStopped, before, false));
  EXPECT_FALSE(LaneChangePassed(RunStatus::kCompleted, before, false));
  ConeCheck hit = after;
  hit.cones_hit = 1;
  EXPECT_FALSE(LaneChangePassed(RunStatus::kCompleted, hit, false));
}

// Driven by the preview driver on the lane-centre line, the uncontrolled car spins at 80 km/h in
// the double lane change, inside the track: the spin is timed before the end, whatever it hit.
TEST(Iso3888Pass, ASpinInsideTheTrackIsASpinBeforeTheEnd) {
  LaneChangeConfig preview;
  preview.UseDriver(LaneChangeDriver::kPreview);
  EXPECT_FALSE(preview.line.smoothest);
  const LaneChangeRun r = RunLaneChange(Base(), LoadControllerSpec("none"),
                                        Iso3888Part::kDoubleLaneChange, 80.0, preview, false);
  EXPECT_TRUE(r.spun_before_end);
  EXPECT_FALSE(r.passed);
  const LaneChangeRun slow = RunLaneChange(Base(), LoadControllerSpec("none"),
                                           Iso3888Part::kDoubleLaneChange, 40.0, preview, false);
  EXPECT_FALSE(slow.spun_before_end);
  EXPECT_TRUE(slow.passed);
}

// The search on a made-up car that fails at 40 km/h, passes 43-57 and again 64-67 km/h: the old
// bisection said "< 40" at once. The grid (40, 45, ..., 140) finds 45-55 and 65, the refinement
// 66 and 67; every speed tried is reported in order, and the traces kept are those of the answer
// and of the lowest failure above it.
TEST(Iso3888Search, AGridThenARefinementFindsThePassesAboveAFailingMinimum) {
  const LaneChangeConfig c;
  int calls = 0;
  const auto passes = [](double v) { return (v >= 43 && v <= 57) || (v >= 64 && v <= 67); };
  const auto runner = [&](double v) {
    ++calls;
    LaneChangeRun r;
    r.entry_speed_kmh = v;
    r.passed = passes(v);
    r.trace.resize(3);
    return r;
  };
  const SpeedSearch s = SearchSpeeds(c, runner);
  EXPECT_DOUBLE_EQ(s.highest_passed_kmh, 67.0);
  EXPECT_FALSE(s.passed_at_max);
  std::vector<double> tried;
  for (const LaneChangeRun& r : s.runs) {
    tried.push_back(r.entry_speed_kmh);
    EXPECT_EQ(r.passed, passes(r.entry_speed_kmh));
    EXPECT_TRUE(r.trace.empty());
  }
  std::vector<double> expected;
  for (double v = 40; v <= 140; v += 5) expected.push_back(v);
  for (double v : {66, 67, 68, 69}) expected.push_back(v);
  EXPECT_EQ(tried, expected);
  EXPECT_EQ(calls, static_cast<int>(expected.size()));  // nothing run twice
  EXPECT_DOUBLE_EQ(s.best.entry_speed_kmh, 67.0);
  EXPECT_EQ(s.best.trace.size(), 3u);
  EXPECT_DOUBLE_EQ(s.first_fail.entry_speed_kmh, 68.0);
  EXPECT_EQ(s.first_fail.trace.size(), 3u);
}

TEST(Iso3888Search, NothingPassingIsNanEverythingPassingIsAtMaxAndTheEndOfTheRangeIsTried) {
  LaneChangeConfig c;
  const auto all = [](bool pass) {
    return [pass](double v) {
      LaneChangeRun r;
      r.entry_speed_kmh = v;
      r.passed = pass;
      r.trace.resize(1);
      return r;
    };
  };
  const SpeedSearch none = SearchSpeeds(c, all(false));
  EXPECT_TRUE(std::isnan(none.highest_passed_kmh));
  EXPECT_FALSE(none.passed_at_max);
  EXPECT_EQ(none.runs.size(), 21u);  // the whole grid: a pass anywhere would have been seen
  EXPECT_DOUBLE_EQ(none.first_fail.entry_speed_kmh, 40.0);
  EXPECT_EQ(none.first_fail.trace.size(), 1u);
  const SpeedSearch every = SearchSpeeds(c, all(true));
  EXPECT_DOUBLE_EQ(every.highest_passed_kmh, 140.0);
  EXPECT_TRUE(every.passed_at_max);
  EXPECT_EQ(every.runs.size(), 21u);
  EXPECT_TRUE(every.first_fail.trace.empty());
  // A range that is not a whole number of steps: 40 ... 60 and then 62.
  c.max_speed_kmh = 62.0;
  const SpeedSearch odd = SearchSpeeds(c, all(true));
  ASSERT_EQ(odd.runs.size(), 6u);
  EXPECT_DOUBLE_EQ(odd.runs.back().entry_speed_kmh, 62.0);
  EXPECT_TRUE(odd.passed_at_max);
}

TEST(Iso3888Cones, BodyCornersRotateWithTheHeading) {
  const VehicleParamsd v;
  const BodyGeometry b;
  const auto c = BodyCorners(10.0, 2.0, 3.14159265358979323846 / 2.0, v, b);
  // Heading +90 deg (SAE: toward +y): the front-left corner lies at +x of the CG... rotated:
  // body x -> ground +y, body y (right) -> ground -x.
  EXPECT_NEAR(c[0][0], 10.0 + 0.5 * b.width_m, 1e-9);  // left side is toward +x
  EXPECT_NEAR(c[0][1], 2.0 + v.cg_to_front_axle_m + b.front_overhang_m, 1e-9);
  EXPECT_NEAR(c[3][0], 10.0 - 0.5 * b.width_m, 1e-9);
  EXPECT_NEAR(c[3][1], 2.0 - v.cg_to_rear_axle_m - b.rear_overhang_m, 1e-9);
}

TEST(Iso3888Run, SlowRunsPassFastRunsFailAndTheProceduresDiffer) {
  const Scenario base = Base();
  const ControllerSpec none = LoadControllerSpec("none");
  const LaneChangeConfig c;
  const LaneChangeRun slow =
      RunLaneChange(base, none, Iso3888Part::kDoubleLaneChange, 40.0, c, false);
  EXPECT_TRUE(slow.passed) << slow.cones.cones_hit << " cones";
  EXPECT_EQ(slow.status, RunStatus::kCompleted);
  // ISO 3888-1 holds the speed, ISO 3888-2 coasts from the entry.
  EXPECT_NEAR(slow.measured_entry_speed_kmh, 40.0, 0.2);
  EXPECT_NEAR(slow.exit_speed_kmh, 40.0, 1.0);
  const LaneChangeRun coast =
      RunLaneChange(base, none, Iso3888Part::kObstacleAvoidance, 40.0, c, false);
  EXPECT_TRUE(coast.passed) << coast.cones.cones_hit << " cones";
  EXPECT_LT(coast.exit_speed_kmh, coast.measured_entry_speed_kmh - 0.5);
  const LaneChangeRun fast =
      RunLaneChange(base, none, Iso3888Part::kDoubleLaneChange, 120.0, c, false);
  EXPECT_FALSE(fast.passed);
  EXPECT_GT(fast.cones.cones_hit, 0);
}

// With the LQ preview driver on the smoothest line ISO 3888-2 tests the car, not the line: the
// line asks at most 0.031 1/m, 8.6 m/s^2 at 60 km/h, within mu = 1.0, yet the uncontrolled
// (oversteering) sedan that passes at 50 km/h spins at 60 (measured: 50 km/h passes with 5.6 m/s^2
// and 4.4 deg of sideslip; 60 km/h reaches 29 deg).
TEST(Iso3888Run, WithTheLqDriverTheObstacleAvoidanceLimitIsTheCarsStability) {
  const Scenario base = Base();
  const ControllerSpec none = LoadControllerSpec("none");
  const LaneChangeConfig c;  // the default driver
  EXPECT_EQ(c.driver_kind, LaneChangeDriver::kLqPreview);
  EXPECT_TRUE(c.line.smoothest);
  const LaneChangeRun pass =
      RunLaneChange(base, none, Iso3888Part::kObstacleAvoidance, 50.0, c, false);
  EXPECT_TRUE(pass.passed) << pass.cones.cones_hit << " cones";
  EXPECT_GT(pass.peak_abs_ay_mps2, 5.0);
  EXPECT_LT(pass.exit_speed_kmh, pass.measured_entry_speed_kmh - 0.5);  // it coasts
  const LaneChangeRun spin =
      RunLaneChange(base, none, Iso3888Part::kObstacleAvoidance, 60.0, c, false);
  EXPECT_FALSE(spin.passed);
  EXPECT_GT(spin.peak_abs_beta_deg, 15.0);
  LaneChangeDriver parsed = LaneChangeDriver::kPreview;
  EXPECT_TRUE(ParseLaneChangeDriver("lq_preview", &parsed));
  EXPECT_EQ(parsed, LaneChangeDriver::kLqPreview);
  EXPECT_FALSE(ParseLaneChangeDriver("lq-preview", &parsed));
}

// The AFS and the driver close a loop of their own. msmc_standards set to track the car's own
// linear response keeps the driver steering after ISO 3888-1 at 80 km/h on mu 1.0, a speed every
// car passes: beyond x = 160 m, on the straight exit, the AFS swings at its 40 deg/s rate limit and
// the driver by about +-100 deg (measured steering-wheel RMS 74 deg; the bare car 0.9 deg). With
// an AFS ten times faster there is no cycle (1.1 deg): the rate limit's phase lag makes it; nor
// with the AFS's reaching term on the switching curve of its rate limit (afs_rate_share 0.5).
TEST(Iso3888Run, ARateLimitedAfsCyclesWithTheLqDriverAfterTheCourse) {
  const Scenario base = Base();
  const LaneChangeConfig c;
  const auto steering_rms_after_the_course = [&](const ControllerSpec& spec) {
    const LaneChangeRun r =
        RunLaneChange(base, spec, Iso3888Part::kDoubleLaneChange, 80.0, c, true);
    EXPECT_TRUE(r.passed) << spec.name;
    double sum = 0.0;
    int n = 0;
    for (const TraceRow& row : r.trace) {
      if (row.x_m <= 160.0) continue;
      sum += row.steer_sw_deg * row.steer_sw_deg;
      ++n;
    }
    EXPECT_GT(n, 100) << spec.name;
    return std::sqrt(sum / std::max(n, 1));
  };
  ControllerSpec own_reference =
      LoadControllerSpec(std::string(YAWLAB_DATA_DIR) + "/controllers/msmc_standards.json");
  own_reference.msmc.reference_bicycle_dynamics = true;
  own_reference.msmc.reference_roll_steer = true;
  EXPECT_GT(steering_rms_after_the_course(own_reference), 30.0);
  EXPECT_LT(steering_rms_after_the_course(LoadControllerSpec("none")), 5.0);
  ControllerSpec fast_afs = own_reference;
  fast_afs.limits.afs_rate_max_radps *= 10.0;
  EXPECT_LT(steering_rms_after_the_course(fast_afs), 5.0);
  // The remedy in the controller, at the real 40 deg/s: the AFS's reaching term on the switching
  // curve of its rate limit (upper_layer.afs_rate_share) leaves no cycle either.
  ControllerSpec rate_curve = own_reference;
  rate_curve.msmc.afs_rate_share = 0.5;
  EXPECT_LT(steering_rms_after_the_course(rate_curve), 5.0);
}

}  // namespace
}  // namespace yawlab
