// Physics facts of the 8-DOF model (model/dynamics.h): loads, steady state against the 2-DOF
// formulas, signs, and Jet derivatives against central differences.
#include "model/dynamics.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/integrator.h"
#include "model/reference_model.h"

namespace yawlab {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

Inputd UniformInput(double mu, double delta_rw_rad = 0.0) {
  Inputd u;
  u.delta_rw_rad = delta_rw_rad;
  u.mu = {mu, mu, mu, mu};
  return u;
}

// Integrates x for duration_s at 1 ms with a fixed input.
Stated Integrate(const VehicleParamsd& p, Stated x, const Inputd& u, double duration_s) {
  const auto f = [&](double, const Stated& s, Stated* d) { Derivative(s, u, p, d); };
  const int n = static_cast<int>(std::lround(duration_s / 1e-3));
  for (int k = 0; k < n; ++k) Rk4Step(f, k * 1e-3, 1e-3, &x);
  return x;
}

TEST(Dynamics, StaticLoadsSumToWeightAndSplitByAxleDistances) {
  VehicleParamsd p;
  const Stated x = InitialState(p, 20.0);
  VehicleOutputs<double> out;
  Stated d;
  Derivative(x, UniformInput(0.9), p, &d, &out);
  double total = 0;
  for (const auto& w : out.wheel) total += w.normal_load_N;
  const double weight = p.mass_kg * p.gravity_mps2;
  EXPECT_NEAR(total, weight, 1e-9 * weight);
  const double l = p.wheelbase_m();
  EXPECT_NEAR(out.wheel[kFl].normal_load_N + out.wheel[kFr].normal_load_N,
              weight * p.cg_to_rear_axle_m / l, 1e-9 * weight);
  EXPECT_NEAR(out.wheel[kRl].normal_load_N + out.wheel[kRr].normal_load_N,
              weight * p.cg_to_front_axle_m / l, 1e-9 * weight);
  EXPECT_DOUBLE_EQ(out.wheel[kFl].normal_load_N, out.wheel[kFr].normal_load_N);
}

TEST(Dynamics, LoadTransferConservesWeightAndBrakingLoadsTheFront) {
  VehicleParamsd p;
  Stated x = InitialState(p, 20.0);
  x[kAxF] = -5.0;  // braking
  x[kAyF] = 4.0;   // right turn
  x[kPhi] = -0.02;
  VehicleOutputs<double> out;
  Stated d;
  Derivative(x, UniformInput(0.9), p, &d, &out);
  double total = 0;
  for (const auto& w : out.wheel) total += w.normal_load_N;
  EXPECT_NEAR(total, p.mass_kg * p.gravity_mps2, 1e-6);
  // [decision] rear sign of eq. 18: braking moves m*|ax|*h/l from the rear axle to the front.
  const double front = out.wheel[kFl].normal_load_N + out.wheel[kFr].normal_load_N;
  const double front_static = p.mass_kg * p.gravity_mps2 * p.cg_to_rear_axle_m / p.wheelbase_m();
  EXPECT_NEAR(front - front_static, p.mass_kg * 5.0 * p.cg_height_m / p.wheelbase_m(), 1e-6);
  EXPECT_GT(out.wheel[kFl].normal_load_N, out.wheel[kFr].normal_load_N);  // right turn: left
  EXPECT_GT(out.wheel[kRl].normal_load_N, out.wheel[kRr].normal_load_N);
}

// Steady state of a low-ay cornering run against eqs. 20-22. Roll steer is not in the 2-DOF model,
// so it is switched off here; the next test checks it separately.
TEST(Dynamics, LowLateralAccelerationSteadyStateMatchesTwoDofModel) {
  VehicleParamsd p;
  p.front_roll_steer_rad_per_rad = 0.0;
  p.rear_roll_steer_rad_per_rad = 0.0;
  p.air_density_kg_per_m3 = 0.0;                             // hold the speed
  const double delta = 10.0 * kDegToRad / p.steering_ratio;  // 10 deg at the steering wheel
  const Stated x = Integrate(p, InitialState(p, 20.0), UniformInput(0.9, delta), 6.0);
  ReferenceModel ref(p, 0.05);
  const ReferenceOutput ss = ref.Targets(delta, x[kVx], 0.9);
  ASSERT_LT(std::abs(x[kVx] * x[kR]), 1.5);  // low lateral acceleration, linear tires
  EXPECT_NEAR(x[kR] / ss.yaw_rate_ss_radps, 1.0, 0.03);
  EXPECT_NEAR(std::atan2(x[kVy], x[kVx]) / ss.beta_ss_rad, 1.0, 0.05);
}

// With roll steer, a neutral-stiffness bicycle turns like one steered by delta_f - delta_r:
// r = vx*(delta + (K_rsf - K_rsr)*phi)/(l + K_US*vx^2) with the roll angle the model settles at.
TEST(Dynamics, RollSteerActsAsTheSteadyStateRollTimesItsCoefficients) {
  VehicleParamsd p;
  p.air_density_kg_per_m3 = 0.0;
  const double delta = 10.0 * kDegToRad / p.steering_ratio;
  const Stated x = Integrate(p, InitialState(p, 20.0), UniformInput(0.9, delta), 6.0);
  const double effective =
      delta + (p.front_roll_steer_rad_per_rad - p.rear_roll_steer_rad_per_rad) * x[kPhi];
  ReferenceModel ref(p, 0.05);
  EXPECT_NEAR(x[kR] / ref.Targets(effective, x[kVx], 0.9).yaw_rate_ss_radps, 1.0, 0.03);
  // Roll balance: phi = -ms*hs*ay / (K_theta - ms*g*hs) in the steady state.
  const double ms_hs = p.sprung_mass_kg * p.roll_arm_m;
  const double ay = x[kVx] * x[kR];
  EXPECT_NEAR(x[kPhi] / (-ms_hs * ay / (p.roll_stiffness_Nm_per_rad - ms_hs * p.gravity_mps2)), 1.0,
              0.03);
  // And it adds oversteer: more yaw rate than without it.
  EXPECT_GT(effective, delta);
}

TEST(Dynamics, PositiveSteerTurnsRightRollsLeftAndLoadsTheLeftWheels) {
  VehicleParamsd p;
  const Stated x = Integrate(p, InitialState(p, 20.0), UniformInput(0.9, 0.02), 2.0);
  EXPECT_GT(x[kR], 0.05);
  EXPECT_LT(x[kPhi], -0.005);  // right turn: body rolls left (right side up)
  EXPECT_GT(x[kY], 0.5);       // drifted to the right of the initial heading
  VehicleOutputs<double> out;
  Stated d;
  Derivative(x, UniformInput(0.9, 0.02), p, &d, &out);
  EXPECT_GT(out.ay_mps2, 1.0);
  EXPECT_GT(out.wheel[kFl].normal_load_N, out.wheel[kFr].normal_load_N + 300.0);
  EXPECT_GT(out.wheel[kRl].normal_load_N, out.wheel[kRr].normal_load_N + 300.0);
}

TEST(Dynamics, BrakingARightWheelYawsTheCarRightAndSlowsIt) {
  VehicleParamsd p;
  Inputd u = UniformInput(0.9);
  u.brake_torque_Nm[kRr] = 600.0;
  const Stated x = Integrate(p, InitialState(p, 20.0), u, 1.0);
  EXPECT_GT(x[kR], 0.005);
  EXPECT_LT(x[kVx], 20.0 - 0.2);
  EXPECT_LT(x[kOmega + kRr], x[kOmega + kRl]);
  Inputd left = UniformInput(0.9);
  left.brake_torque_Nm[kFl] = 600.0;
  EXPECT_LT(Integrate(p, InitialState(p, 20.0), left, 1.0)[kR], -0.005);
}

TEST(Dynamics, ALockedWheelDoesNotSpinBackwards) {
  VehicleParamsd p;
  Stated x = InitialState(p, 10.0);
  x[kOmega + kRl] = 0.0;
  Inputd u = UniformInput(0.9);
  u.brake_torque_Nm[kRl] = 2000.0;
  Stated d;
  VehicleOutputs<double> out;
  Derivative(x, u, p, &d, &out);
  EXPECT_EQ(d[kOmega + kRl], 0.0);
  EXPECT_DOUBLE_EQ(out.wheel[kRl].slip_ratio, -1.0);
  EXPECT_TRUE(std::isfinite(out.wheel[kRl].longitudinal_force_N));
  EXPECT_LT(out.wheel[kRl].longitudinal_force_N, 0.0);  // a locked wheel still brakes
}

TEST(Dynamics, StraightCoastingDeceleratesByAeroDragAlone) {
  VehicleParamsd p;
  const Stated x = InitialState(p, 30.0);
  Stated d;
  Derivative(x, UniformInput(0.9), p, &d);
  const double drag = 0.5 * p.air_density_kg_per_m3 * p.drag_coefficient * p.frontal_area_m2 * 900;
  EXPECT_NEAR(d[kVx], -drag / p.mass_kg, 1e-12);
  EXPECT_EQ(d[kR], 0.0);
  EXPECT_EQ(d[kVy], 0.0);
}

TEST(Dynamics, SmallAngleSinCosIsExactToRoundOff) {
  for (double x = -0.5; x <= 0.5; x += 1e-3) {
    double s, c;
    SinCosSmall(x, &s, &c);
    EXPECT_NEAR(s, std::sin(x), 2e-16);
    EXPECT_NEAR(c, std::cos(x), 2e-16);
  }
}

// A random state in the envelope the model is used in, away from the kinks (zero slip, clamps).
Stated RandomState(std::mt19937* rng, const VehicleParamsd& p) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u01(*rng); };
  Stated x;
  x[kX] = uniform(-50, 50);
  x[kY] = uniform(-50, 50);
  x[kPsi] = uniform(-3, 3);
  x[kVx] = uniform(5, 40);
  x[kVy] = uniform(-2, 2);
  x[kR] = uniform(-0.8, 0.8);
  x[kPhi] = uniform(-0.08, 0.08);
  x[kP] = uniform(-0.5, 0.5);
  for (int i = 0; i < kNumWheels; ++i) {
    const double slip = (u01(*rng) < 0.5 ? -1 : 1) * uniform(0.005, 0.25);
    x[kOmega + i] = x[kVx] * (1 + slip) / p.wheel_radius_m;
    x[kFs + i] = uniform(-3000, 3000);
  }
  x[kAxF] = uniform(-6, 3);
  x[kAyF] = uniform(-6, 6);
  return x;
}

// The simulator's call (constants computed once, position rates kept on a re-evaluation) gives the
// very bits of the plain call, at random states and inputs.
TEST(Dynamics, PrecomputedConstantsAndKeptPositionRatesGiveTheSameBits) {
  const VehicleParamsd p;
  const DerivativeConstants<double> constants(p);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Stated x = RandomState(&rng, p);
    Inputd u = UniformInput(0.2 + 0.8 * (trial % 10) / 10.0, 0.05 * std::sin(trial));
    u.brake_torque_Nm[trial % 4] = 300.0;
    Stated plain, once, kept;
    VehicleOutputs<double> plain_out, once_out, kept_out;
    Derivative(x, u, p, &plain, &plain_out);
    Derivative(x, u, p, constants, &once, &once_out);
    kept.fill(-1.0);
    Derivative(x, u, p, constants, &kept, &kept_out, /*position_rates=*/false);
    for (int i = 0; i < kStateSize; ++i) {
      ASSERT_EQ(once[i], plain[i]) << kStateNames[i];
      const bool position = i == kX || i == kY || i == kPsi;
      ASSERT_EQ(kept[i], position ? -1.0 : plain[i]) << kStateNames[i];
    }
    EXPECT_EQ(once_out.ax_mps2, plain_out.ax_mps2);
    EXPECT_EQ(kept_out.ay_mps2, plain_out.ay_mps2);
  }
}

// The derivative of the right-hand side by ceres::Jet (the fitter's path) against central
// differences, at 300 random states, for every state component and for the steering input.
TEST(Dynamics, JetDerivativesMatchCentralDifferences) {
  using Jet = ceres::Jet<double, kStateSize + 1>;
  const VehicleParamsd p;
  const VehicleParams<Jet> pj = p.cast<Jet>();
  std::mt19937 rng(7);
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Stated x = RandomState(&rng, p);
    Inputd u = UniformInput(0.2 + 0.8 * (trial % 10) / 10.0, 0.05 * std::sin(trial));
    u.brake_torque_Nm[trial % 4] = 300.0;
    State<Jet> xj;
    for (int i = 0; i < kStateSize; ++i) xj[i] = Jet(x[i], i);
    Input<Jet> uj;
    uj.delta_rw_rad = Jet(u.delta_rw_rad, kStateSize);
    for (int i = 0; i < kNumWheels; ++i) {
      uj.mu[i] = Jet(u.mu[i]);
      uj.brake_torque_Nm[i] = Jet(u.brake_torque_Nm[i]);
      uj.drive_torque_Nm[i] = Jet(0.0);
    }
    State<Jet> dj;
    Derivative(xj, uj, pj, &dj);
    for (int j = 0; j <= kStateSize; ++j) {
      const double h = j < kStateSize ? 1e-6 * std::max(1.0, std::abs(x[j])) : 1e-7;
      Stated xp = x, xm = x;
      Inputd up = u, um = u;
      if (j < kStateSize) {
        xp[j] += h;
        xm[j] -= h;
      } else {
        up.delta_rw_rad += h;
        um.delta_rw_rad -= h;
      }
      Stated dp, dm;
      Derivative(xp, up, p, &dp);
      Derivative(xm, um, p, &dm);
      for (int i = 0; i < kStateSize; ++i) {
        const double fd = (dp[i] - dm[i]) / (2 * h);
        const double ad = dj[i].v[j];
        // Central differences are good to ~1e-6 relative here; the scale is the row's largest
        // sensitivity so that tiny entries are judged against what matters in that row.
        double row_scale = 1.0;
        for (int k = 0; k <= kStateSize; ++k) row_scale = std::max(row_scale, std::abs(dj[i].v[k]));
        ASSERT_NEAR(ad, fd, 2e-5 * row_scale)
            << "d(xdot[" << i << "])/d(" << (j < kStateSize ? kStateNames[j] : "delta") << ")"
            << " at trial " << trial;
        ++compared;
      }
    }
    Stated d0;
    Derivative(x, u, p, &d0);
    for (int i = 0; i < kStateSize; ++i) {
      EXPECT_NEAR(dj[i].a, d0[i], 1e-12 * std::max(1.0, std::abs(d0[i])));  // same values
    }
  }
  EXPECT_EQ(compared, 300 * (kStateSize + 1) * kStateSize);
}

}  // namespace
}  // namespace yawlab
