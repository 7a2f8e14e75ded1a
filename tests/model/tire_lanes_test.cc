// The tire loop's lanes (model/lanes.h): on double, the model evaluates both wheels of an axle at
// once; every rate and output must be the one-wheel-at-a-time value to the bit. The reference is
// the same model on OneLane, a double that is not double, so it takes the one-lane path with the
// very same double operations.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "model/dynamics.h"

namespace yawlab {
namespace {

struct OneLane {
  double v = 0.0;
  OneLane() = default;
  explicit OneLane(double x) : v(x) {}
};
inline OneLane operator+(OneLane a, OneLane b) { return OneLane(a.v + b.v); }
inline OneLane operator-(OneLane a, OneLane b) { return OneLane(a.v - b.v); }
inline OneLane operator*(OneLane a, OneLane b) { return OneLane(a.v * b.v); }
inline OneLane operator/(OneLane a, OneLane b) { return OneLane(a.v / b.v); }
inline OneLane operator-(OneLane a) { return OneLane(-a.v); }
inline OneLane& operator+=(OneLane& a, OneLane b) { return a = a + b; }
inline bool operator<(OneLane a, OneLane b) { return a.v < b.v; }
inline bool operator>(OneLane a, OneLane b) { return a.v > b.v; }
inline bool operator<=(OneLane a, OneLane b) { return a.v <= b.v; }
inline OneLane abs(OneLane a) { return OneLane(std::abs(a.v)); }
inline OneLane sqrt(OneLane a) { return OneLane(std::sqrt(a.v)); }
inline OneLane sin(OneLane a) { return OneLane(std::sin(a.v)); }
inline OneLane cos(OneLane a) { return OneLane(std::cos(a.v)); }

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(TireLanes, DoubleTakesAxlePairsAndOneLaneTakesOneWheel) {
  EXPECT_EQ(TireLanes<double>::kCount, YAWLAB_HAVE_DOUBLE_PAIRS ? 2 : 1);
  EXPECT_EQ(TireLanes<OneLane>::kCount, 1);
}

// Random states and inputs reaching every branch of the tire loop: braking and driving slips,
// locked and backward-braked wheels, lifted wheels (negative loads clamped), saturated and linear
// tires, steer beyond the small-angle range, friction per wheel.
TEST(TireLanes, AxlePairsGiveEachWheelsOneLaneValueToTheBit) {
  const VehicleParamsd p;
  const VehicleParams<OneLane> q = p.cast<OneLane>();
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  for (int trial = 0; trial < 20000; ++trial) {
    Stated x{};
    x[kPsi] = uniform(-3, 3);
    x[kVx] = trial % 50 == 0 ? uniform(0.0, 1.0) : uniform(1, 45);
    x[kVy] = uniform(-4, 4);
    x[kR] = uniform(-1.5, 1.5);
    x[kPhi] = uniform(-0.1, 0.1);
    x[kP] = uniform(-0.5, 0.5);
    for (int i = 0; i < kNumWheels; ++i) {
      const double slip = uniform(-1.2, 0.6);
      x[kOmega + i] = u01(rng) < 0.05 ? 0.0 : x[kVx] * (1 + slip) / p.wheel_radius_m;
      x[kFs + i] = uniform(-5000, 5000);
    }
    x[kAxF] = uniform(-12, 6);
    x[kAyF] = uniform(-15, 15);  // beyond what a wheel's load carries: lifted wheels
    x[kSteerLag] = uniform(-0.7, 0.7);
    Inputd u;
    u.delta_rw_rad = uniform(-0.7, 0.7);
    for (int i = 0; i < kNumWheels; ++i) {
      u.mu[i] = uniform(0.05, 1.2);
      u.brake_torque_Nm[i] = u01(rng) < 0.5 ? uniform(0, 3000) : 0.0;
      u.drive_torque_Nm[i] = u01(rng) < 0.3 ? uniform(0, 1500) : 0.0;
    }
    State<OneLane> xq;
    Input<OneLane> uq;
    for (int i = 0; i < kStateSize; ++i) xq[i] = OneLane(x[i]);
    uq.delta_rw_rad = OneLane(u.delta_rw_rad);
    for (int i = 0; i < kNumWheels; ++i) {
      uq.mu[i] = OneLane(u.mu[i]);
      uq.brake_torque_Nm[i] = OneLane(u.brake_torque_Nm[i]);
      uq.drive_torque_Nm[i] = OneLane(u.drive_torque_Nm[i]);
    }
    Stated d;
    VehicleOutputs<double> out;
    Derivative(x, u, p, &d, &out);
    State<OneLane> dq;
    VehicleOutputs<OneLane> outq;
    Derivative(xq, uq, q, &dq, &outq);
    for (int i = 0; i < kStateSize; ++i) {
      ASSERT_TRUE(SameBits(d[i], dq[i].v))
          << "trial " << trial << ": " << kStateNames[i] << " " << d[i] << " against " << dq[i].v;
    }
    for (int i = 0; i < kNumWheels; ++i) {
      const WheelForces<double>& w = out.wheel[i];
      const WheelForces<OneLane>& wq = outq.wheel[i];
      for (const auto& [got, want] : {std::pair{w.normal_load_N, wq.normal_load_N.v},
                                      {w.slip_ratio, wq.slip_ratio.v},
                                      {w.tan_slip_angle, wq.tan_slip_angle.v},
                                      {w.wheel_speed_mps, wq.wheel_speed_mps.v},
                                      {w.longitudinal_force_N, wq.longitudinal_force_N.v},
                                      {w.lateral_force_ss_N, wq.lateral_force_ss_N.v},
                                      {w.force_x_N, wq.force_x_N.v},
                                      {w.force_y_N, wq.force_y_N.v}}) {
        ASSERT_TRUE(SameBits(got, want)) << "trial " << trial << ", wheel " << i;
      }
    }
    ASSERT_TRUE(SameBits(out.ay_mps2, outq.ay_mps2.v)) << trial;
  }
}

}  // namespace
}  // namespace yawlab
