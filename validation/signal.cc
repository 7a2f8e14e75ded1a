#include "validation/signal.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/units.h"

namespace yawlab {
namespace {

struct Biquad {
  double b0, b1, b2, a1, a2;
};

// Digital Butterworth low-pass of even order as cascaded biquads (bilinear transform, cutoff
// prewarped): each analog section w_c^2 / (s^2 + 2 zeta_k w_c s + w_c^2) with
// zeta_k = sin(pi (2k + 1) / (2 order)), k = 0 .. order/2 - 1.
std::vector<Biquad> ButterworthSections(double sample_rate_hz, double cutoff_hz, int order) {
  if (order < 2 || order % 2 != 0) throw std::invalid_argument("Butterworth order must be even");
  if (!(cutoff_hz > 0.0) || !(cutoff_hz < 0.5 * sample_rate_hz)) {
    throw std::invalid_argument("Butterworth cutoff must lie in (0, Nyquist)");
  }
  const double w = std::tan(kPi * cutoff_hz / sample_rate_hz);
  std::vector<Biquad> sections;
  for (int k = 0; k < order / 2; ++k) {
    const double zeta = std::sin(kPi * (2 * k + 1) / (2.0 * order));
    const double a0 = 1.0 + 2.0 * zeta * w + w * w;
    const double b = w * w / a0;
    sections.push_back(
        {b, 2.0 * b, b, 2.0 * (w * w - 1.0) / a0, (1.0 - 2.0 * zeta * w + w * w) / a0});
  }
  return sections;
}

// Runs the sections over x (direct form II transposed), each starting in the steady state of
// x.front() so that a constant signal passes unchanged.
void FilterForward(const std::vector<Biquad>& sections, std::vector<double>* x) {
  if (x->empty()) return;
  for (const Biquad& s : sections) {
    const double x0 = x->front();
    double z2 = (s.b2 - s.a2) * x0;
    double z1 = (s.b1 - s.a1) * x0 + z2;
    for (double& v : *x) {
      const double in = v;
      const double out = s.b0 * in + z1;
      z1 = s.b1 * in - s.a1 * out + z2;
      z2 = s.b2 * in - s.a2 * out;
      v = out;
    }
  }
}

}  // namespace

double SampleRateHz(const std::vector<double>& t) {
  if (t.size() < 2) throw std::invalid_argument("a signal needs at least two samples");
  return static_cast<double>(t.size() - 1) / (t.back() - t.front());
}

double MeanOver(const std::vector<double>& t, const std::vector<double>& v, double from_s,
                double to_s, int* count) {
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= from_s && t[i] <= to_s) {
      sum += v[i];
      ++n;
    }
  }
  if (count != nullptr) *count = n;
  return n > 0 ? sum / n : 0.0;
}

size_t FirstIndexAtOrAfter(const std::vector<double>& t, double t_s) {
  return static_cast<size_t>(std::lower_bound(t.begin(), t.end(), t_s) - t.begin());
}

LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y) {
  LinearFit fit;
  fit.n = static_cast<int>(std::min(x.size(), y.size()));
  if (fit.n < 2) {
    fit.slope = fit.intercept = fit.r_squared = NAN;
    return fit;
  }
  double mx = 0, my = 0;
  for (int i = 0; i < fit.n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= fit.n;
  my /= fit.n;
  double sxx = 0, sxy = 0, syy = 0;
  for (int i = 0; i < fit.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0.0)) {
    fit.slope = fit.intercept = fit.r_squared = NAN;
    return fit;
  }
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  fit.r_squared = syy > 0.0 ? sxy * sxy / (sxx * syy) : 1.0;
  return fit;
}

double InterpolateAt(const std::vector<double>& t, const std::vector<double>& v, double t_query) {
  if (t.empty() || !(t_query >= t.front()) || !(t_query <= t.back())) return NAN;
  const size_t i = FirstIndexAtOrAfter(t, t_query);
  if (i == 0) return v[0];
  const double w = (t_query - t[i - 1]) / (t[i] - t[i - 1]);
  return v[i - 1] + w * (v[i] - v[i - 1]);
}

double FirstCrossing(const std::vector<double>& t, const std::vector<double>& v, double level,
                     bool rising, size_t from) {
  for (size_t i = std::max<size_t>(from, 1); i < v.size(); ++i) {
    const bool crossed =
        rising ? (v[i - 1] < level && v[i] >= level) : (v[i - 1] > level && v[i] <= level);
    if (crossed) {
      const double w = (level - v[i - 1]) / (v[i] - v[i - 1]);
      return t[i - 1] + w * (t[i] - t[i - 1]);
    }
  }
  return NAN;
}

std::vector<double> ZeroPhaseButterworth(const std::vector<double>& v, double sample_rate_hz,
                                         double cutoff_hz, int order) {
  if (v.empty()) return v;
  const std::vector<Biquad> sections = ButterworthSections(sample_rate_hz, cutoff_hz, order);
  const size_t pad = static_cast<size_t>(std::lround(sample_rate_hz));  // 1 s each side
  std::vector<double> x;
  x.reserve(v.size() + 2 * pad);
  x.insert(x.end(), pad, v.front());
  x.insert(x.end(), v.begin(), v.end());
  x.insert(x.end(), pad, v.back());
  FilterForward(sections, &x);
  std::reverse(x.begin(), x.end());
  FilterForward(sections, &x);
  std::reverse(x.begin(), x.end());
  return std::vector<double>(x.begin() + static_cast<long>(pad),
                             x.begin() + static_cast<long>(pad + v.size()));
}

std::vector<double> RunningAverage(const std::vector<double>& v, int window) {
  const int half = std::max(0, window / 2);
  const int n = static_cast<int>(v.size());
  std::vector<double> out(v.size());
  for (int i = 0; i < n; ++i) {
    const int lo = std::max(0, i - half), hi = std::min(n - 1, i + half);
    double sum = 0.0;
    for (int j = lo; j <= hi; ++j) sum += v[j];
    out[i] = sum / (hi - lo + 1);
  }
  return out;
}

std::vector<double> TimeDerivative(const std::vector<double>& t, const std::vector<double>& v) {
  const size_t n = v.size();
  std::vector<double> d(n, 0.0);
  if (n < 2) return d;
  d[0] = (v[1] - v[0]) / (t[1] - t[0]);
  d[n - 1] = (v[n - 1] - v[n - 2]) / (t[n - 1] - t[n - 2]);
  for (size_t i = 1; i + 1 < n; ++i) d[i] = (v[i + 1] - v[i - 1]) / (t[i + 1] - t[i - 1]);
  return d;
}

}  // namespace yawlab
