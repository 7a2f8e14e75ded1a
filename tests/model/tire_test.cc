// The Dugoff tire (model/tire.h): linear region, friction circle, symmetry, locked wheel.
#include "model/tire.h"

#include <gtest/gtest.h>

#include <cmath>

namespace yawlab {
namespace {

const DugoffParams<double> kTire{40000.0, 50000.0, 0.015};

TEST(Dugoff, SmallSlipIsLinearInTheStiffnesses) {
  const TireForces<double> f = DugoffForces(kTire, 0.0, std::tan(0.005), 3500.0, 0.9, 20.0);
  EXPECT_NEAR(f.lateral_N, 40000.0 * std::tan(0.005), 1e-6);
  EXPECT_NEAR(f.longitudinal_N, 0.0, 1e-12);
  const TireForces<double> g = DugoffForces(kTire, -0.01, 0.0, 3500.0, 0.9, 20.0);
  EXPECT_NEAR(g.longitudinal_N, 50000.0 * -0.01 / 0.99, 1e-6);  // C*lambda/(1-|lambda|)
}

TEST(Dugoff, CombinedForceNeverExceedsTheFrictionCircle) {
  for (double lambda = -1.0; lambda <= 0.5; lambda += 0.01) {
    for (double alpha = -1.2; alpha <= 1.2; alpha += 0.01) {
      const TireForces<double> f = DugoffForces(kTire, lambda, std::tan(alpha), 3500.0, 0.8, 25.0);
      ASSERT_TRUE(std::isfinite(f.lateral_N) && std::isfinite(f.longitudinal_N));
      ASSERT_LE(std::hypot(f.lateral_N, f.longitudinal_N), 0.8 * 3500.0 * (1 + 1e-12))
          << "lambda " << lambda << " alpha " << alpha;
    }
  }
}

TEST(Dugoff, LateralForceIsOddMonotoneAndApproachesMuFz) {
  double previous = 0.0;
  for (double alpha = 0.01; alpha < 1.25; alpha += 0.01) {
    const double f = DugoffForces(kTire, 0.0, std::tan(alpha), 4000.0, 0.9, 0.0).lateral_N;
    EXPECT_DOUBLE_EQ(f, -DugoffForces(kTire, 0.0, -std::tan(alpha), 4000.0, 0.9, 0.0).lateral_N);
    EXPECT_GT(f, previous);
    previous = f;
  }
  // Dugoff reaches mu*Fz only asymptotically: 98 % of it at 69 deg of slip (no speed reduction).
  EXPECT_GT(previous, 0.98 * 0.9 * 4000.0);
}

TEST(Dugoff, BrakingSlipTakesLateralForceAway) {
  const double a = std::tan(0.05);
  const double free_rolling = DugoffForces(kTire, 0.0, a, 3500.0, 0.4, 20.0).lateral_N;
  const double braked = DugoffForces(kTire, -0.2, a, 3500.0, 0.4, 20.0).lateral_N;
  EXPECT_LT(braked, 0.5 * free_rolling);
}

TEST(Dugoff, LockedWheelIsFiniteAndSlidesAtTheFrictionLimit) {
  const TireForces<double> f = DugoffForces(kTire, -1.0, 0.0, 3500.0, 0.9, 0.0);
  EXPECT_TRUE(std::isfinite(f.longitudinal_N));
  EXPECT_NEAR(f.longitudinal_N, -0.9 * 3500.0, 1.0);
}

TEST(Dugoff, ZeroLoadGivesZeroForce) {
  const TireForces<double> f = DugoffForces(kTire, -0.1, 0.1, 0.0, 0.9, 20.0);
  EXPECT_EQ(f.lateral_N, 0.0);
  EXPECT_EQ(f.longitudinal_N, 0.0);
}

}  // namespace
}  // namespace yawlab
