// Signal tools for the standard tests (validation/fmvss126.h, iso7401.h, iso3888.h): a sampled
// signal is a time vector t (s, increasing) and a value vector v of the same length.
#pragma once

#include <cstddef>
#include <vector>

namespace yawlab {

struct LinearFit {
  double slope = 0.0;
  double intercept = 0.0;
  double r_squared = 0.0;
  int n = 0;
};
// Least-squares line y = slope * x + intercept; n < 2 or constant x gives NaN slope.
LinearFit FitLine(const std::vector<double>& x, const std::vector<double>& y);

// The mean sample rate (Hz) of t; throws std::invalid_argument for fewer than two samples.
double SampleRateHz(const std::vector<double>& t);

// The mean of v over the samples with from_s <= t <= to_s; 0 when there are none. *count, when
// given, is set to their number.
double MeanOver(const std::vector<double>& t, const std::vector<double>& v, double from_s,
                double to_s, int* count = nullptr);

// The index of the first sample at or after t_s (t.size() when there is none).
size_t FirstIndexAtOrAfter(const std::vector<double>& t, double t_s);

// Linear interpolation of v(t) at `t_query`; NaN outside [t.front(), t.back()].
double InterpolateAt(const std::vector<double>& t, const std::vector<double>& v, double t_query);

// The first time at or after index `from` where v crosses `level` (v[i-1] < level <= v[i] when
// `rising`, v[i-1] > level >= v[i] otherwise), linearly interpolated; NaN if it never does.
double FirstCrossing(const std::vector<double>& t, const std::vector<double>& v, double level,
                     bool rising, size_t from = 0);

// Zero-phase Butterworth low-pass: a digital Butterworth of even `order` (bilinear transform with
// a prewarped cutoff, cascaded biquads) run forward and then backward, i.e. 2*order poles and a
// gain of 0.5 (-6 dB) at cutoff_hz. The signal is padded with 1 s of its first and last values.
// Throws std::invalid_argument for an odd order or a cutoff outside (0, Nyquist).
std::vector<double> ZeroPhaseButterworth(const std::vector<double>& v, double sample_rate_hz,
                                         double cutoff_hz, int order = 6);

// Centred running average over `window` samples (odd; shortened at the ends).
std::vector<double> RunningAverage(const std::vector<double>& v, int window);

// dv/dt by central differences (one-sided at the ends).
std::vector<double> TimeDerivative(const std::vector<double>& t, const std::vector<double>& v);

}  // namespace yawlab
