#include "control/mu_from_lateral_force.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace yawlab {
namespace {

constexpr int kMaxHalvings = 24;
constexpr double kNarrowEnough = 1e-4;

// |F| in closed form: each tire's force is c * k * mu * (2 - k * m * mu) below its knee 1 / (k m)
// and c / m above it (m = 1 - |lambda|), all with the sign `sign`.
struct PiecewiseForce {
  double rise[4], bend[4], top[4], knee[4];  // 2 c k, c k^2 m, c / m, 1 / (k m): sign applied
  double At(double mu) const {
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) sum += mu < knee[i] ? mu * (rise[i] - bend[i] * mu) : top[i];
    return sum;
  }
  double SlopeAt(double mu) const {
    double slope = 0.0;
    for (int i = 0; i < 4; ++i) slope += mu < knee[i] ? rise[i] - 2.0 * bend[i] * mu : 0.0;
    return slope;
  }
};

// False when the tires push both ways (|F| need not be monotonic) or none pushes.
bool MakePiecewise(const FourTireLateral& tires, PiecewiseForce* f) {
  int sign = 0;
  double c[4], k[4], m[4];
  for (int i = 0; i < 4; ++i) {
    const DugoffSlipTerms<double>& s = tires.slips[i];
    c[i] = s.c_alpha;
    k[i] = tires.load_N[i] * s.reduction / (2.0 * s.combined_N);
    m[i] = 1.0 - s.abs_lambda;
    const double push = c[i] * k[i];
    if (push == 0.0) continue;
    const int wheel_sign = push > 0.0 ? 1 : -1;
    if (sign != 0 && wheel_sign != sign) return false;
    sign = wheel_sign;
  }
  if (sign == 0) return false;
  for (int i = 0; i < 4; ++i) {
    const double cs = sign * c[i];
    f->rise[i] = 2.0 * cs * k[i];
    f->bend[i] = cs * k[i] * k[i] * m[i];
    f->knee[i] = k[i] * m[i] > 0.0 ? 1.0 / (k[i] * m[i]) : std::numeric_limits<double>::infinity();
    f->top[i] = m[i] > 0.0 ? cs / m[i] : 0.0;  // m = 0: never reached, the knee is infinite
  }
  return true;
}

// The lowest mu in [lo, hi] at which f reaches target_N, given f(lo) < target_N <= f(hi). From lo,
// piece by piece (a piece ends at the next knee): the rising root of the piece's quadratic, if it
// lies on the piece; else on to the next. NaN if not found (rounding): then every midpoint is
// evaluated.
double Root(const PiecewiseForce& f, double target_N, double lo, double hi) {
  double mu = lo;
  for (int it = 0; it < 8; ++it) {
    // The quadratic of the piece mu lies on: a2 mu^2 + a1 mu + a0.
    double a2 = 0.0, a1 = 0.0, a0 = 0.0, piece_end = hi;
    for (int i = 0; i < 4; ++i) {
      if (mu < f.knee[i]) {
        a1 += f.rise[i];
        a2 -= f.bend[i];
        if (f.knee[i] < piece_end) piece_end = f.knee[i];
      } else {
        a0 += f.top[i];
      }
    }
    // a2 <= 0 < a1 and a0 < target_N: the root on the rising branch, without cancellation.
    const double root_term = a1 + std::sqrt(std::max(a1 * a1 + 4.0 * a2 * (target_N - a0), 0.0));
    if (!(root_term > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double root = 2.0 * (target_N - a0) / root_term;
    if (root <= piece_end) return std::max(root, mu);
    mu = piece_end;  // the root lies beyond this piece: start the next one at its end
  }
  return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double FourTireLateral::Force(double mu) const {
  double sum = 0.0;
  for (int i = 0; i < 4; ++i) sum += DugoffForcesAt(slips[i], load_N[i], mu).lateral_N;
  return std::abs(sum);
}

double MuForLateralForceByBisection(const FourTireLateral& tires, double target_N, double lo,
                                    double hi) {
  if (tires.Force(lo) >= target_N) return lo;
  if (tires.Force(hi) <= target_N) return hi;
  for (int it = 0; it < kMaxHalvings && hi - lo > kNarrowEnough; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tires.Force(mid) < target_N ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double MuForLateralForce(const FourTireLateral& tires, double target_N, double lo, double hi,
                         BisectionPath* memory) {
  static_assert(BisectionPath::kMaxLevels == kMaxHalvings);
  PiecewiseForce f;
  if (!MakePiecewise(tires, &f)) return MuForLateralForceByBisection(tires, target_N, lo, hi);
  // The ends, decided as the bisection's tests decide them, unless the closed form is too near the
  // target to tell: its rounding differs from the tires' by about 1e-15 of the force.
  const double at_lo = f.At(lo), at_hi = f.At(hi);
  const auto too_near = [&](double at) {
    return std::abs(at - target_N) <= 1e-9 * (target_N + at);
  };
  if (too_near(at_lo) ? tires.Force(lo) >= target_N : at_lo >= target_N) return lo;
  if (too_near(at_hi) ? tires.Force(hi) <= target_N : at_hi <= target_N) return hi;
  const double root = Root(f, target_N, lo, hi);
  const double slope = f.SlopeAt(root);
  if (!(slope > 0.0)) return MuForLateralForceByBisection(tires, target_N, lo, hi);
  // A midpoint nearer the root than the root's rounding error (about 1e-15 * target / slope, with
  // a thousandfold margin) is evaluated.
  const double doubt = 1e-9 + 1e-12 * target_N / slope;
  // > 0: the root lies above mid (exactly when mid < root), as the bisection's test would say.
  const auto above = [&](double mid) {
    const double side = root - mid;
    return std::abs(side) <= doubt ? target_N - tires.Force(mid) : side;
  };
  BisectionPath scratch;
  BisectionPath& path = memory != nullptr ? *memory : scratch;
  int level = 0;
  if (path.levels > 0 && path.low_end[0] == lo && path.high_end[0] == hi) {
    // The previous path, as far as the sides agree.
    while (level < path.levels && (above(path.mid[level]) > 0.0) == path.rose[level]) ++level;
    if (level == path.levels) return path.answer;
    lo = path.low_end[level];
    hi = path.high_end[level];
  }
  for (; level < kMaxHalvings && hi - lo > kNarrowEnough; ++level) {
    const double mid = 0.5 * (lo + hi);
    const double side = above(mid);
    path.low_end[level] = lo;
    path.high_end[level] = hi;
    path.mid[level] = mid;
    path.rose[level] = side > 0.0;
    lo = side > 0.0 ? mid : lo;  // selects of a double, not branches: either side is as likely
    hi = side > 0.0 ? hi : mid;
  }
  path.levels = level;
  path.answer = 0.5 * (lo + hi);
  return path.answer;
}

}  // namespace yawlab
