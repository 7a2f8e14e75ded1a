// The closed-form inversion (control/mu_from_lateral_force.h) gives the bisection's answer to the
// bit, on random tires of every kind (pushing one way or both, saturated, locked, unloaded) and on
// ties.
#include "control/mu_from_lateral_force.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "model/tire.h"
#include "model/vehicle_params.h"

namespace yawlab {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

FourTireLateral RandomTires(std::mt19937_64& rng, bool mixed_signs) {
  const VehicleParamsd p;  // the paper car
  const DugoffParams<double> front = AxleTire(p, true), rear = AxleTire(p, false);
  std::uniform_real_distribution<double> slip(-0.3, 0.3), angle(0.0, 0.15), load(0.0, 6000.0),
      speed(2.0, 40.0), unit(0.0, 1.0);
  const double sign = unit(rng) < 0.5 ? -1.0 : 1.0;
  FourTireLateral t;
  for (int i = 0; i < 4; ++i) {
    double lambda = slip(rng);
    if (unit(rng) < 0.05) lambda = -1.0;  // locked
    double tan_alpha = sign * angle(rng);
    if (mixed_signs && i >= 2) tan_alpha = -tan_alpha;
    t.slips[i] = DugoffSlips(i < 2 ? front : rear, lambda, tan_alpha, speed(rng));
    t.load_N[i] = unit(rng) < 0.05 ? 0.0 : load(rng);  // a lifted wheel now and then
  }
  return t;
}

TEST(MuFromLateralForce, GivesTheBisectionsAnswerToTheBit) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int inside = 0;
  for (int n = 0; n < 200000; ++n) {
    const FourTireLateral tires = RandomTires(rng, n % 4 == 0);
    // Targets across the whole range the forces span on [0.1, 1], and beyond it.
    const double target = (0.05 + 1.1 * unit(rng)) * tires.Force(1.0);
    const double expected = MuForLateralForceByBisection(tires, target, 0.1, 1.0);
    const double got = MuForLateralForce(tires, target, 0.1, 1.0);
    ASSERT_TRUE(SameBits(got, expected)) << "case " << n << ": " << got << " against " << expected;
    inside += expected > 0.1 && expected < 1.0;
  }
  EXPECT_GT(inside, 100000);  // most cases were bisected, not answered at an end
}

// Ties: a target equal to the force at an end or at the bisection's first midpoints, where the
// closed form cannot tell the side and the tires must be evaluated.
TEST(MuFromLateralForce, GivesTheBisectionsAnswerOnTies) {
  std::mt19937_64 rng(3);
  const double first = 0.5 * (0.1 + 1.0), second = 0.5 * (0.1 + first), third = 0.5 * (first + 1.0);
  for (int n = 0; n < 20000; ++n) {
    const FourTireLateral tires = RandomTires(rng, false);
    for (double mu : {0.1, 1.0, first, second, third}) {
      const double target = tires.Force(mu);
      ASSERT_TRUE(SameBits(MuForLateralForce(tires, target, 0.1, 1.0),
                           MuForLateralForceByBisection(tires, target, 0.1, 1.0)))
          << "case " << n << ", target the force at mu = " << mu;
    }
  }
}

// With a memory of the previous call's path, as the friction estimator calls it: targets and
// tires that drift from sample to sample (the path is reused for some levels), jump now and then
// (it is not), and ties.
TEST(MuFromLateralForce, WithAMemoryOfThePathGivesTheBisectionsAnswerToTheBit) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  BisectionPath memory;
  FourTireLateral tires = RandomTires(rng, false);
  double share = 0.5;  // of the force at mu = 1
  int reused = 0;
  for (int n = 0; n < 100000; ++n) {
    if (n % 500 == 0) tires = RandomTires(rng, n % 1000 == 0);  // a jump, now and then mixed
    for (double& load : tires.load_N) load *= 1.0 + 1e-4 * (unit(rng) - 0.5);
    share = std::clamp(share + 1e-3 * (unit(rng) - 0.5), 0.02, 1.1);
    double target = share * tires.Force(1.0);
    if (n % 97 == 0) target = tires.Force(0.5 * (0.1 + 1.0));  // a tie at the first midpoint
    const BisectionPath before = memory;
    const double got = MuForLateralForce(tires, target, 0.1, 1.0, &memory);
    const double expected = MuForLateralForceByBisection(tires, target, 0.1, 1.0);
    ASSERT_TRUE(SameBits(got, expected)) << "case " << n << ": " << got << " against " << expected;
    reused += before.levels >= 4 && memory.levels >= 4 &&
              std::equal(before.rose, before.rose + 4, memory.rose);
  }
  EXPECT_GT(reused, 50000);  // most calls share their first levels with the previous one
}

TEST(MuFromLateralForce, TheAnswerBracketsTheTarget) {
  std::mt19937_64 rng(7);
  for (int n = 0; n < 1000; ++n) {
    const FourTireLateral tires = RandomTires(rng, false);
    const double target = 0.5 * (tires.Force(0.1) + tires.Force(1.0));
    if (!(tires.Force(1.0) > tires.Force(0.1))) continue;
    const double mu = MuForLateralForce(tires, target, 0.1, 1.0);
    // Within the bisection's 1e-4 of the crossing: the force is below the target 1e-4 lower and
    // at or above it 1e-4 higher (the force never falls as mu rises).
    EXPECT_LT(tires.Force(mu - 1e-4), target) << n;
    EXPECT_GE(tires.Force(mu + 1e-4), target) << n;
  }
}

}  // namespace
}  // namespace yawlab
