// The smoothest line through a lane-change course (validation/smoothest_line.h): a body driven
// exactly along it hits no cone of the real (non-linearised) check, and it asks for far less
// curvature than the lane-centre line.
#include "validation/smoothest_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/io/scenario_io.h"
#include "validation/iso3888.h"

namespace yawlab {
namespace {

Scenario Base() {
  return LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/standard/base_80kmh_mu1.json");
}

// The path's largest curvature |y''| / (1 + y'^2)^1.5 from its points (central differences).
double PeakCurvature(const Path& p) {
  const std::vector<double>&x = p.x_m(), &y = p.y_m();
  double peak = 0.0;
  for (size_t i = 1; i + 1 < x.size(); ++i) {
    const double h = x[i + 1] - x[i];
    const double d1 = (y[i + 1] - y[i - 1]) / (2.0 * h);
    const double d2 = (y[i + 1] - 2.0 * y[i] + y[i - 1]) / (h * h);
    peak = std::max(peak, std::abs(d2) / std::pow(1.0 + d1 * d1, 1.5));
  }
  return peak;
}

// A body driven exactly along `p`: heading along the path, one row every 5 cm.
std::vector<TraceRow> AlongPath(const Path& p) {
  std::vector<TraceRow> trace;
  const std::vector<double>&x = p.x_m(), &y = p.y_m();
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    for (double u = 0.0; u < 1.0; u += 0.2) {
      TraceRow row{};
      row.t_s = static_cast<double>(trace.size()) * 0.01;
      row.x_m = x[i] + u * (x[i + 1] - x[i]);
      row.y_m = y[i] + u * (y[i + 1] - y[i]);
      row.psi_rad = std::atan2(y[i + 1] - y[i], x[i + 1] - x[i]);
      trace.push_back(row);
    }
  }
  return trace;
}

TEST(SmoothestLine, TheBodyAlongItHitsNoConeAndItAsksForFarLessCurvatureThanTheCentreline) {
  const Scenario base = Base();
  const BodyGeometry body = DefaultBody(base.vehicle);
  for (Iso3888Part part : {Iso3888Part::kDoubleLaneChange, Iso3888Part::kObstacleAvoidance}) {
    const Track t = MakeIso3888Track(part, body.width_m, 30.0);
    DriverLine line;
    line.smoothest = true;
    line.clearance_m = 0.1;
    const Path smooth = SmoothestDriverPath(t, base.vehicle, body, line, 60.0);
    // The exact corner check (cos and sin of the heading, not the solver's small angles):
    // nothing crosses a boundary, and the solver's 0.1 m clearance is nearly all kept.
    const ConeCheck check = CheckCones(t, AlongPath(smooth), base.vehicle, body);
    EXPECT_EQ(check.cones_hit, 0) << Iso3888PartName(part);
    EXPECT_TRUE(check.reached_end);
    const Path centre = t.DriverPath(DriverLine());
    EXPECT_EQ(CheckCones(t, AlongPath(centre), base.vehicle, body).cones_hit, 0);
    // The lane-centre line of ISO 3888-2 blends 3.3 m over the 13.5 m free section: 0.09 1/m,
    // 19.5 m/s^2 at 53 km/h. The smoothest line uses every lane's slack and crosses the gates at
    // an angle.
    EXPECT_LT(PeakCurvature(smooth), 0.4 * PeakCurvature(centre)) << Iso3888PartName(part);
  }
}

// Where the paper sedan stops passing ISO 3888-1 on mu 0.6 (81 km/h with the shipped controller;
// issue 9 asks for 84), the line the driver follows asks for nearly all of the road's friction at
// its sharpest point: a point mass on it at 84 km/h needs 0.84 of mu g, about the most this plant
// gives at all (docs/tuning-to-standards.md, "Where ISO 3888-1 on mu 0.6 fails").
TEST(SmoothestLine, TheDoubleLaneChangeLineAsksForMostOfMuPoint6GAt84KmH) {
  const Scenario base = Base();
  const BodyGeometry body = DefaultBody(base.vehicle);
  const Track t = MakeIso3888Track(Iso3888Part::kDoubleLaneChange, body.width_m, 30.0);
  DriverLine line;
  line.smoothest = true;
  line.clearance_m = 0.1;
  const double v = 84.0 / 3.6, mu_g = 0.6 * 9.81;
  const double ay = v * v * PeakCurvature(SmoothestDriverPath(t, base.vehicle, body, line, 60.0));
  EXPECT_GT(ay, 0.8 * mu_g) << "peak lateral acceleration along the line " << ay;
  EXPECT_LT(ay, 0.9 * mu_g) << "peak lateral acceleration along the line " << ay;
}

// A 1.6 m wide body, 2 m ahead of and behind its CG, kept 0.1 m from the boundaries.
LineBody SmallBody() { return {2.0, 2.0, 0.8, 0.1}; }

TEST(SmoothestLine, TheSolverMeetsItsConstraintsAndHoldsTheEndsStraight) {
  const LineBody body = SmallBody();
  // Two gates 3 m apart sideways, 15 m apart along the course.
  const std::vector<Gate> gates = {{0.0, 10.0, -1.1, 1.1}, {25.0, 35.0, -4.1, -1.9}};
  const SmoothestLine line = SolveSmoothestLine(gates, body);
  EXPECT_LT(line.max_violation_m, 1e-3);
  EXPECT_NEAR(line.y_m.front(), 0.0, 1e-6);
  EXPECT_NEAR(line.y_m[1], 0.0, 1e-6);
  EXPECT_NEAR(line.y_m.back(), line.y_m[line.y_m.size() - 2], 1e-6);
  // A 3 m shift within 25 m plus the gates' lengths: a curvature of the order of 4 * 3 / 25^2.
  EXPECT_GT(line.peak_curvature_per_m, 0.005);
  EXPECT_LT(line.peak_curvature_per_m, 0.05);
}

TEST(SmoothestLine, AGateNarrowerThanTheBodyIsAnError) {
  const LineBody body = SmallBody();
  EXPECT_THROW(SolveSmoothestLine({{0.0, 10.0, -0.85, 0.85}}, body), std::invalid_argument);
  EXPECT_THROW(SolveSmoothestLine({}, body), std::invalid_argument);
}

}  // namespace
}  // namespace yawlab
