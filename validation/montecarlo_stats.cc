#include "validation/montecarlo_stats.h"

#include <algorithm>
#include <cmath>

namespace yawlab {

double BinomialCdf(size_t k, size_t n, double p) {
  if (k >= n || p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  const double dn = static_cast<double>(n), lp = std::log(p), lq = std::log1p(-p);
  const double log_n_fact = std::lgamma(dn + 1.0);
  double sum = 0.0;
  for (size_t j = 0; j <= k; ++j) {
    const double dj = static_cast<double>(j);
    sum += std::exp(log_n_fact - std::lgamma(dj + 1.0) - std::lgamma(dn - dj + 1.0) + dj * lp +
                    (dn - dj) * lq);
  }
  return std::min(1.0, sum);
}

namespace {

// The p in [0, 1] where the decreasing function f(p) crosses `target`, by bisection.
template <class F>
double Crossing(F f, double target) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (f(mid) > target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace

std::pair<double, double> ClopperPearson(size_t failures, size_t trials, double confidence) {
  if (trials == 0) return {0.0, 1.0};
  const double tail = 0.5 * (1.0 - confidence);
  const size_t k = std::min(failures, trials), n = trials;
  // P(X >= k) = 1 - P(X <= k - 1) grows with p; P(X <= k) falls with p.
  const double lower =
      k == 0 ? 0.0 : Crossing([&](double p) { return BinomialCdf(k - 1, n, p); }, 1.0 - tail);
  const double upper =
      k == n ? 1.0 : Crossing([&](double p) { return BinomialCdf(k, n, p); }, tail);
  return {lower, upper};
}

double Percentile(const std::vector<double>& sorted, double p) {
  const size_t m = sorted.size();
  if (m == 1) return sorted[0];
  const double h = static_cast<double>(m - 1) * std::clamp(p, 0.0, 1.0);
  const size_t lo = std::min(static_cast<size_t>(std::floor(h)), m - 2);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

}  // namespace yawlab
