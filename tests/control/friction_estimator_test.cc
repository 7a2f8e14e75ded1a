// The friction estimator (control/friction_estimator.h): it inverts its own tire model exactly,
// says nothing where the tires are linear, never believes less than the car is using, and in closed
// loop learns the paper scenarios' roads from what the car measures.
#include "control/friction_estimator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "control/io/controller_io.h"
#include "control/nominal_model.h"
#include "model/tire.h"
#include "sim/io/scenario_io.h"
#include "sim/simulator.h"

namespace yawlab {
namespace {

// A steady sample of the nominal car: the lateral force the nominal Dugoff tires give at these slip
// angles on friction mu, measured as ay = sum(Fy)/m; free-rolling wheels.
Measurement SteadySample(const VehicleParamsd& p, double vx, double beta, double r, double delta,
                         double mu, FrictionEvidence* e) {
  const double a = p.cg_to_front_axle_m, b = p.cg_to_rear_axle_m;
  const double tan_f = std::tan(delta - beta - a * r / vx), tan_r = std::tan(-beta + b * r / vx);
  const DugoffParams<double> tire = AxleTire(p, true);  // both axles alike on Table 1's car
  // The estimator's loads depend on ay: iterate ay to its fixed point.
  double ay = 0.0;
  for (int it = 0; it < 50; ++it) {
    const AxleLoads axle = NominalAxleLoads(p, 0.0);
    const double transfer = p.mass_kg * ay * p.cg_height_m / p.track_width_m;
    double sum = 0.0;
    for (int i = 0; i < kNumWheels; ++i) {
      const double share =
          IsFront(i) ? p.front_roll_stiffness_ratio : 1.0 - p.front_roll_stiffness_ratio;
      const double load = 0.5 * (IsFront(i) ? axle.front_N : axle.rear_N) +
                          (IsLeft(i) ? 1.0 : -1.0) * share * transfer;
      sum += DugoffForces(tire, 0.0, IsFront(i) ? tan_f : tan_r, load, mu, vx).lateral_N;
    }
    ay = sum / p.mass_kg;
  }
  Measurement m;
  m.vx_mps = vx;
  m.yaw_rate_radps = r;
  m.ay_mps2 = ay;
  m.delta_driver_rad = delta;
  for (int i = 0; i < kNumWheels; ++i) {
    const double v = vx + (IsLeft(i) ? 0.5 : -0.5) * p.track_width_m * r;
    m.omega_radps[i] = v / p.wheel_radius_m;
  }
  *e = {beta, 0.0, 0.0, delta};
  return m;
}

double Settle(FrictionEstimator* est, const Measurement& m, const FrictionEvidence& e) {
  for (int k = 0; k < 2000; ++k) est->Update(m, e, 1e-3);
  return est->mu();
}

TEST(FrictionEstimator, InvertsItsOwnTireModelOnASaturatedCar) {
  const VehicleParamsd p;
  for (double mu : {0.2, 0.4, 0.8}) {
    FrictionEstimator est(p, FrictionEstimatorConfig{});
    FrictionEvidence e;
    // Slip angles of about 0.12 rad: far beyond the linear range on every one of these roads.
    const Measurement m = SteadySample(p, 22.0, -0.08, 0.08, 0.08, mu, &e);
    ASSERT_LT(std::abs(m.ay_mps2), 1.001 * mu * p.gravity_mps2);
    const double estimate = Settle(&est, m, e);
    EXPECT_NEAR(estimate, mu, 0.01 * mu) << "mu " << mu;
    EXPECT_NEAR(est.evidence_mu(), mu, 0.005 * mu);
  }
}

TEST(FrictionEstimator, SaysNothingWhereTheTiresAreLinearAndNeverBelievesLessThanTheCarUses) {
  const VehicleParamsd p;
  FrictionEstimator est(p, FrictionEstimatorConfig{});
  FrictionEvidence e;
  // 0.01 rad slip angles on mu = 0.4: about 0.1 g, the tires linear: mu is not observable.
  const Measurement linear = SteadySample(p, 22.0, -0.005, 0.02, 0.012, 0.4, &e);
  EXPECT_DOUBLE_EQ(Settle(&est, linear, e), 1.0);  // the dry-road belief stays
  EXPECT_TRUE(std::isnan(est.evidence_mu()));
  // After a saturated stretch on ice the belief is low; the car then measurably uses 0.5 g.
  const Measurement ice = SteadySample(p, 22.0, -0.08, 0.08, 0.08, 0.2, &e);
  EXPECT_NEAR(Settle(&est, ice, e), 0.2, 0.01);
  Measurement used = linear;
  used.ay_mps2 = 0.5 * p.gravity_mps2;
  used.ax_mps2 = 0.0;
  e.beta_rad = 0.0;
  for (int k = 0; k < 300; ++k) est.Update(used, e, 1e-3);
  EXPECT_GE(est.mu(), 0.49);
}

TEST(FrictionEstimator, ReturnsTowardTheDryRoadWithoutEvidence) {
  const VehicleParamsd p;
  FrictionEstimatorConfig c;
  c.rise_time_constant_s = 1.0;
  FrictionEstimator est(p, c);
  FrictionEvidence e;
  EXPECT_NEAR(Settle(&est, SteadySample(p, 22.0, -0.08, 0.08, 0.08, 0.3, &e), e), 0.3, 0.01);
  Measurement straight;
  straight.vx_mps = 22.0;
  straight.omega_radps.fill(22.0 / p.wheel_radius_m);
  e = FrictionEvidence{};
  for (int k = 0; k < 1000; ++k) est.Update(straight, e, 1e-3);  // one time constant
  EXPECT_NEAR(est.mu(), 1.0 - 0.7 * std::exp(-1.0), 0.01);
}

// In closed loop on the paper's scenarios, with the plant 10-15 % off the nominal car: the road
// once the tires have saturated, and the ice within a quarter of a second of reaching it.
TEST(FrictionEstimator, LearnsThePaperRoadsInClosedLoop) {
  const std::string data = YAWLAB_DATA_DIR;
  const ControllerSpec spec = LoadControllerSpec(data + "/controllers/msmc_start.json");
  ASSERT_EQ(spec.msmc.friction.source, FrictionSource::kEstimated);
  {
    const Scenario s = LoadScenario(data + "/scenarios/jturn_slippery.json");
    const std::unique_ptr<Controller> c = MakeController(spec);
    const SimulationResult r = Simulate(s, c.get());
    double worst = 0.0;
    for (const TraceRow& row : r.trace) {
      if (row.t_s >= 3.0) worst = std::max(worst, std::abs(row.diagnostics.mu_belief - 0.4));
    }
    EXPECT_LT(worst, 0.06);  // 15 %
  }
  {
    const Scenario s = LoadScenario(data + "/scenarios/jturn_ice_entry.json");
    const std::unique_ptr<Controller> c = MakeController(spec);
    const SimulationResult r = Simulate(s, c.get());
    double before = 0.0, after = 1.0;
    for (const TraceRow& row : r.trace) {
      if (row.t_s > 2.5 && row.t_s < 3.0) before = std::max(before, row.diagnostics.mu_belief);
      if (std::abs(row.t_s - 3.25) < 1e-9) after = row.diagnostics.mu_belief;
    }
    EXPECT_GT(before, 0.7);  // mu = 0.9: the belief does not sink on a dry road
    EXPECT_LT(after, 0.35);  // mu = 0.2 from t = 3 s
  }
}

}  // namespace
}  // namespace yawlab
