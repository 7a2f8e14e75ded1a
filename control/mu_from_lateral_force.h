// The friction coefficient at which four Dugoff tires, at fixed slips and wheel loads, give a
// lateral force: the inversion at the heart of the friction estimator
// (control/friction_estimator.h).
//
// Contract. MuForLateralForce returns the answer of this bisection, to the bit:
//   lo when |F(lo)| >= target; hi when |F(hi)| <= target; otherwise [lo, hi] halved, keeping the
//   half whose lower end has |F| < target, at most 24 times and while wider than 1e-4, and the
//   midpoint of what is left;
// where F(mu) = sum over the wheels of DugoffForcesAt(slips[i], load[i], mu).lateral_N.
//
// How. Below its saturation point mu_i = 1 / (k_i (1 - |lambda_i|)), with k_i = F_z,i * reduction_i
// / (2 * combined_i), a tire's lateral force is c_alpha,i * k_i * mu * (2 - k_i (1 - |lambda_i|)
// mu); above it, c_alpha,i / (1 - |lambda_i|). Where every tire pushes the same way, |F| is
// therefore non-decreasing and piecewise quadratic, and its crossing of the target is solved in
// closed form. The ends and each halving are then decided from the closed form and that root; a
// value too close to call is decided by evaluating F, as the bisection does. Tires pushing both
// ways (|F| need not be monotonic): the bisection itself.
//
// Memory. The halvings are one dependent chain. Given the previous call's path (its brackets,
// midpoints and sides, level by level), a call whose root lies on the same sides of the first
// levels' midpoints follows the same path there: those levels are checked by comparisons that do
// not depend on one another, and the chain resumes at the first level whose side differs. The
// friction estimator's root moves little from one sample to the next. The answer is the same with
// or without a memory.
#pragma once

#include <array>

#include "model/tire.h"

namespace yawlab {

struct FourTireLateral {
  std::array<DugoffSlipTerms<double>, 4> slips;
  std::array<double, 4> load_N{};
  // |sum of the four lateral forces| on friction mu.
  double Force(double mu) const;
};

// The halvings of one call, for the next (see Memory above).
struct BisectionPath {
  static constexpr int kMaxLevels = 24;
  int levels = 0;  // none yet; low_end[0], high_end[0] are the bracket it started from
  double low_end[kMaxLevels], high_end[kMaxLevels], mid[kMaxLevels];  // before each halving
  bool rose[kMaxLevels];  // the root lay above the midpoint: the low end rose to it
  double answer = 0.0;
};

double MuForLateralForce(const FourTireLateral& tires, double target_N, double lo, double hi,
                         BisectionPath* memory = nullptr);
// That bisection itself: the definition, and the way where the tires push both ways.
double MuForLateralForceByBisection(const FourTireLateral& tires, double target_N, double lo,
                                    double hi);

}  // namespace yawlab
