// The statistics of `yawlab montecarlo` (docs/montecarlo.md "Statistics").
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace yawlab {

// P(X <= k) for X ~ Binomial(n, p), summed term by term in log space (exact to rounding).
double BinomialCdf(size_t k, size_t n, double p);

// The exact (Clopper-Pearson) two-sided interval for a binomial probability after `failures` of
// `trials`, at `confidence` (0.95: the 2.5 % and 97.5 % tails): the lower end is the p at which
// P(X >= failures) = (1 - confidence) / 2 (0 when failures = 0), the upper end the p at which
// P(X <= failures) = (1 - confidence) / 2 (1 when failures = trials); found by bisection on the
// binomial distribution function, to 1e-15. These are the beta quantiles
// Beta((1-c)/2; k, n-k+1) and Beta((1+c)/2; k+1, n-k). trials = 0 gives [0, 1].
std::pair<double, double> ClopperPearson(size_t failures, size_t trials, double confidence = 0.95);

// The p-quantile (p in [0, 1]) of `sorted` (ascending, finite, non-empty) by linear interpolation
// between order statistics (Hyndman and Fan's type 7, R's and NumPy's default): h = (m - 1) p,
// x[floor h] + (h - floor h) (x[floor h + 1] - x[floor h]) for m values.
double Percentile(const std::vector<double>& sorted, double p);

}  // namespace yawlab
