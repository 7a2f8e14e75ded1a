#include "sim/maneuver.h"

#include <algorithm>
#include <cmath>

#include "model/units.h"

namespace yawlab {
namespace {}

double SteeringProfile::SteerSwDeg(double t_s) const {
  const double t = t_s - start_s;
  switch (kind) {
    case Kind::kRamp: {
      if (t <= 0.0) return 0.0;
      const double duration = end_s - start_s;
      if (duration <= 0.0 || t >= duration) return amplitude_deg;
      return amplitude_deg * t / duration;
    }
    case Kind::kStep: {
      if (t < 0.0) return 0.0;
      if (rate_deg_per_s <= 0.0) return amplitude_deg;
      return std::copysign(std::min(std::abs(amplitude_deg), rate_deg_per_s * t), amplitude_deg);
    }
    case Kind::kSine: {
      if (t < 0.0 || t > cycles * period_s) return 0.0;
      return amplitude_deg * std::sin(2.0 * kPi * t / period_s);
    }
    case Kind::kPaperDlc: {
      if (t < 0.0) return 0.0;
      if (t <= period_s) return amplitude_deg * std::sin(2.0 * kPi * t / period_s);
      const double t2 = t - period_s - pause_s;
      if (t2 < 0.0 || t2 > period_s) return 0.0;
      return -amplitude_deg * std::sin(2.0 * kPi * t2 / period_s);
    }
    case Kind::kSineWithDwell: {
      // A*sin(2*pi*f*t) up to its second peak (3/4 of a period, where it equals -A), held for
      // dwell_s, then the last quarter period back to zero (FMVSS 126 S7.9).
      if (t < 0.0) return 0.0;
      const double w = 2.0 * kPi * frequency_hz;
      const double t_peak2 = 0.75 / frequency_hz;
      if (t <= t_peak2) return amplitude_deg * std::sin(w * t);
      if (t <= t_peak2 + dwell_s) return -amplitude_deg;
      const double t3 = t - dwell_s;
      if (t3 <= 1.0 / frequency_hz) return amplitude_deg * std::sin(w * t3);
      return 0.0;
    }
    case Kind::kIncreasing: {
      if (t <= 0.0) return 0.0;
      const double value = rate_deg_per_s * t;
      if (amplitude_deg != 0.0 && std::abs(value) > std::abs(amplitude_deg)) {
        return std::copysign(std::abs(amplitude_deg), value);
      }
      return value;
    }
    case Kind::kTable: {
      if (table_time_s.empty()) return 0.0;
      if (t_s <= table_time_s.front()) return table_steer_deg.front();
      if (t_s >= table_time_s.back()) return table_steer_deg.back();
      const auto it = std::upper_bound(table_time_s.begin(), table_time_s.end(), t_s);
      const size_t i = static_cast<size_t>(it - table_time_s.begin());
      const double t0 = table_time_s[i - 1], t1 = table_time_s[i];
      const double w = (t_s - t0) / (t1 - t0);
      return table_steer_deg[i - 1] + w * (table_steer_deg[i] - table_steer_deg[i - 1]);
    }
  }
  return 0.0;
}

double SteeringProfile::EndOfMotion_s() const {
  switch (kind) {
    case Kind::kRamp:
      return end_s;
    case Kind::kStep:
      return rate_deg_per_s > 0.0 ? start_s + std::abs(amplitude_deg) / rate_deg_per_s : start_s;
    case Kind::kSine:
      return start_s + cycles * period_s;
    case Kind::kPaperDlc:
      return start_s + 2.0 * period_s + pause_s;
    case Kind::kSineWithDwell:
      return start_s + 1.0 / frequency_hz + dwell_s;
    case Kind::kIncreasing:
      return rate_deg_per_s > 0.0 && amplitude_deg != 0.0
                 ? start_s + std::abs(amplitude_deg) / rate_deg_per_s
                 : start_s;
    case Kind::kTable:
      return table_time_s.empty() ? 0.0 : table_time_s.back();
  }
  return 0.0;
}

const char* SteeringProfile::KindName(Kind kind) {
  switch (kind) {
    case Kind::kRamp:
      return "ramp";
    case Kind::kStep:
      return "step";
    case Kind::kSine:
      return "sine";
    case Kind::kPaperDlc:
      return "paper_dlc";
    case Kind::kSineWithDwell:
      return "sine_with_dwell";
    case Kind::kIncreasing:
      return "increasing";
    case Kind::kTable:
      return "table";
  }
  return "?";
}

}  // namespace yawlab
