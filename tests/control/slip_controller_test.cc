// The lower layer (control/slip_controller.h): wheel selection, the Dugoff inverse and holding
// lambda_d on a braked wheel.
#include "control/slip_controller.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/nominal_model.h"
#include "model/tire.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

// Asks the lower layer for a constant yaw moment from t = 1 s, straight ahead.
class ConstantMoment final : public Controller {
 public:
  explicit ConstantMoment(double mz) : mz_(mz) {}
  std::string Name() const override { return "constant_moment"; }
  void Reset(const VehicleParamsd& nominal) override {
    slip_ = std::make_unique<SlipController>(nominal, config_);
  }
  ActuatorCommand Step(const Measurement& m, double dt, ControllerDiagnostics* d) override {
    ActuatorCommand c;
    LowerLayerContext ctx;
    ctx.mu = m.truth.mu[0];
    c.brake_torque_Nm = slip_->Step(m.t_s >= 1.0 ? mz_ : 0.0, m, ctx, dt, d);
    d->mz_cmd_Nm = mz_;
    return c;
  }
  SlipControllerConfig config_;

 private:
  double mz_;
  std::unique_ptr<SlipController> slip_;
};

Scenario StraightAhead(double mu) {
  Scenario s = LoadScenario(std::string(YAWLAB_DATA_DIR) + "/scenarios/jturn_slippery.json");
  s.steering.amplitude_deg = 0.0;
  s.friction.mu = mu;
  s.duration_s = 3.0;
  return s;
}

TEST(SlipController, HoldsTheDesiredSlipOnABrakedWheelInAStraightLine) {
  for (double mu : {0.4, 0.9}) {
    ConstantMoment c(1200.0);  // toward a right turn: the right rear wheel is braked
    const SimulationResult r = Simulate(StraightAhead(mu), &c);
    int checked = 0;
    for (const TraceRow& row : r.trace) {
      EXPECT_EQ(row.brake_Nm[kRl], 0.0);
      EXPECT_EQ(row.brake_Nm[kFl], 0.0);
      EXPECT_EQ(row.brake_Nm[kFr], 0.0);
      if (row.t_s < 1.3) continue;  // 0.3 s to reach the target through the rate-limited brake
      ASSERT_TRUE(std::isfinite(row.diagnostics.lambda_d[kRr]));
      EXPECT_LT(row.diagnostics.lambda_d[kRr], 0.0);
      EXPECT_NEAR(row.slip_ratio[kRr], row.diagnostics.lambda_d[kRr], 0.01) << "t " << row.t_s;
      ++checked;
    }
    EXPECT_GT(checked, 150);
    EXPECT_GT(r.final_state[kR], 0.0);  // and the car yaws right
    EXPECT_GT(r.metrics.slip_hold_share, 0.85) << "mu " << mu;
  }
}

TEST(SlipController, NegativeMomentBrakesTheLeftRearAndSmallMomentsNothing) {
  const VehicleParamsd p;
  SlipController slip(p, SlipControllerConfig());
  Measurement m;
  m.vx_mps = 20.0;
  for (double& w : m.omega_radps) w = 20.0 / p.wheel_radius_m;
  LowerLayerContext ctx;
  ControllerDiagnostics d;
  auto t = slip.Step(-1500.0, m, ctx, 1e-3, &d);
  EXPECT_GT(t[kRl], 0.0);
  EXPECT_EQ(t[kRr], 0.0);
  EXPECT_TRUE(std::isfinite(d.lambda_d[kRl]));
  EXPECT_FALSE(std::isfinite(d.lambda_d[kRr]));
  ControllerDiagnostics d2;
  t = slip.Step(1.0, m, ctx, 1e-3, &d2);
  for (double torque : t) EXPECT_EQ(torque, 0.0);
}

TEST(NominalModel, DugoffInverseGivesTheAskedForceAndRespectsTheCap) {
  const VehicleParamsd p;
  const DugoffParams<double> tire = AxleTire(p, true);  // both axles alike on Table 1's car
  for (double tan_alpha : {0.0, 0.03, 0.08}) {
    for (double force : {100.0, 800.0, 1500.0}) {
      const double lambda =
          DugoffBrakingSlipFor(p, true, force, 3500.0, tan_alpha, 0.9, 20.0, 0.3, 0.0);
      ASSERT_LT(lambda, 0.0);
      const double got = -DugoffForces(tire, lambda, tan_alpha, 3500.0, 0.9, 20.0).longitudinal_N;
      EXPECT_NEAR(got, force, 1.0) << "tan_alpha " << tan_alpha;
    }
  }
  // More than the capped slip can give: the cap.
  EXPECT_DOUBLE_EQ(DugoffBrakingSlipFor(p, true, 3000.0, 3500.0, 0.05, 0.4, 20.0, 0.08, 0.0),
                   -0.08);
}

TEST(NominalModel, ParabolaPeaksAtMuFzAndItsInverseRoundTrips) {
  const double c = 80000.0, fz = 6000.0, mu = 0.5;
  const double peak_alpha = 2 * mu * fz / c;
  EXPECT_NEAR(ParabolicAxleForce(peak_alpha, c, fz, mu), mu * fz, 1e-9);
  EXPECT_NEAR(ParabolicAxleSlope(peak_alpha * (1 - 1e-12), c, fz, mu), 0.0, 1e-3);
  EXPECT_NEAR(ParabolicAxleSlope(0.0, c, fz, mu), c, 1e-9);
  EXPECT_DOUBLE_EQ(ParabolicAxleForce(2 * peak_alpha, c, fz, mu), mu * fz);
  for (double f = -2900; f <= 2900; f += 100) {
    EXPECT_NEAR(ParabolicAxleForce(ParabolicAxleSlipAngle(f, c, fz, mu), c, fz, mu), f, 1e-6);
  }
}

// Four-wheel braking: a moment against the yaw rate (oversteer correction) goes to the outer
// front wheel with front_share_oversteer = 1; a moment with the yaw rate (understeer) to the inner
// rear wheel with front_share_understeer = 0; shares in between split it, and each axle keeps its
// own slip cap.
TEST(SlipController, SharesTheMomentBetweenTheFrontAndRearWheelOfTheBrakedSide) {
  const Scenario s = StraightAhead(0.9);
  SlipControllerConfig config;
  config.front_share_oversteer = 1.0;
  config.front_share_understeer = 0.0;
  config.max_front_brake_slip = 0.12;
  config.max_brake_slip = 0.03;
  SlipController slip(s.vehicle, config);
  Measurement m;
  m.vx_mps = 20.0;
  m.yaw_rate_radps = 0.3;  // a right turn
  m.ay_mps2 = 6.0;
  for (double& w : m.omega_radps) w = 20.0 / s.vehicle.wheel_radius_m;
  LowerLayerContext ctx;
  ctx.mu = 0.9;
  ControllerDiagnostics d;
  std::array<double, kNumWheels> t{};
  for (int k = 0; k < 100; ++k) t = slip.Step(-3000.0, m, ctx, 1e-3, &d);  // less yaw: oversteer
  EXPECT_GT(t[kFl], 0.0);                                                  // the outer front wheel
  EXPECT_EQ(t[kRl], 0.0);
  EXPECT_EQ(t[kFr] + t[kRr], 0.0);
  EXPECT_GE(d.lambda_d[kFl], -0.12 - 1e-12);
  EXPECT_LT(d.lambda_d[kFl], -0.03);  // beyond the rear cap: the front has its own
  slip.Reset();
  d = ControllerDiagnostics();
  for (int k = 0; k < 100; ++k) t = slip.Step(3000.0, m, ctx, 1e-3, &d);  // more yaw: understeer
  EXPECT_GT(t[kRr], 0.0);                                                 // the inner rear wheel
  EXPECT_EQ(t[kFr], 0.0);
  EXPECT_EQ(t[kFl] + t[kRl], 0.0);
  EXPECT_GE(d.lambda_d[kRr], -0.03 - 1e-12);
  config.front_share_oversteer = 0.5;
  SlipController half(s.vehicle, config);
  for (int k = 0; k < 100; ++k) t = half.Step(-3000.0, m, ctx, 1e-3, &d);
  EXPECT_GT(t[kFl], 0.0);
  EXPECT_GT(t[kRl], 0.0);
}

}  // namespace
}  // namespace yawlab
