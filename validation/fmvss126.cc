#include "validation/fmvss126.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "model/io/csv.h"
#include "model/io/table.h"
#include "model/units.h"
#include "validation/driver_model.h"
#include "validation/report_cells.h"

namespace yawlab {
namespace {

std::vector<double> Minus(std::vector<double> v, double offset) {
  for (double& x : v) x -= offset;
  return v;
}

std::vector<double> Scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

double RoundTo(double value, double step) { return std::round(value / step) * step; }

const char* DirectionName(int direction) { return direction < 0 ? "left" : "right"; }

void AppendNote(Fmvss126Figures* f, const std::string& text) {
  f->note += (f->note.empty() ? "" : "; ") + text;
}

// The S5.2 criteria and the two conditions of a simulation (peak found, no spin), from the
// figures (fmvss126.h): every pass_* flag and the verdict.
void Judge(const Fmvss126Config& config, Fmvss126Figures* f) {
  f->pass_peak = f->peak.found && f->peak.value >= config.min_peak_degps;
  f->pass_1000 = f->pass_peak && std::abs(f->ratio_1000) <= config.ratio_1000_max;
  f->pass_1750 = f->pass_peak && std::abs(f->ratio_1750) <= config.ratio_1750_max;
  f->pass_displacement =
      !f->displacement_applies || f->lateral_displacement_m >= config.displacement_min_m;
  f->pass_spin = std::isfinite(f->peak_abs_beta_rad) &&
                 f->peak_abs_beta_rad < config.spin_beta_deg * kDegToRad;
  f->pass = f->events.ok && f->pass_peak && f->pass_1000 && f->pass_1750 && f->pass_displacement &&
            f->pass_spin;
}

std::string SpinNote(const Fmvss126Figures& f, const Fmvss126Config& config) {
  if (!std::isfinite(f.peak_abs_beta_rad))
    return "no sideslip record: the spin check cannot be made";
  return fmt::format("spun: peak |beta| = {:.1f} deg >= {:.0f} deg",
                     f.peak_abs_beta_rad * kRadToDeg, config.spin_beta_deg);
}

}  // namespace

Fmvss126Signals SignalsFromTrace(const std::vector<TraceRow>& trace) {
  Fmvss126Signals s;
  for (const TraceRow& row : trace) {
    s.t_s.push_back(row.t_s);
    s.steer_sw_deg.push_back(row.steer_sw_deg);
    s.yaw_rate_degps.push_back(row.yaw_rate_radps * kRadToDeg);
    s.ay_mps2.push_back(row.ay_mps2);
    s.y_m.push_back(row.y_m);
    s.beta_rad.push_back(row.beta_rad);
  }
  return s;
}

double MinAmplitudeHoldingRateDeg(const Fmvss126Config& config) {
  const double w = 2.0 * kPi * config.frequency_hz;
  return config.rate_threshold_deg_per_s / (w * std::cos(w * config.rate_hold_s));
}

Fmvss126Events DetectEvents(const std::vector<double>& t_s,
                            const std::vector<double>& steer_filtered_deg,
                            const Fmvss126Config& config) {
  Fmvss126Events e;
  if (t_s.size() < 3 || steer_filtered_deg.size() != t_s.size()) {
    e.error = "too few samples";
    return e;
  }
  const double fs = SampleRateHz(t_s);
  const int window = 2 * static_cast<int>(std::lround(0.5 * config.rate_average_s * fs)) + 1;
  const std::vector<double> rate = RunningAverage(TimeDerivative(t_s, steer_filtered_deg), window);
  // S7.11.5.1: the first instant |rate| > 75 deg/s from which it stays above for 200 ms; if it
  // does not stay, the next instant it exceeds 75 deg/s is tried, and so on.
  // [decision] A 0.7 Hz sine of amplitude A has the rate A w cos(w t) (w = 2 pi 0.7), which holds
  // 75 deg/s for 200 ms from the start only if A > 75 / (w cos(0.2 w)) = 26.8 deg
  // (MinAmplitudeHoldingRateDeg; the 0.1 s averaging lowers the rate a little more). Below that
  // (the 1.5A run of a car with A below about 18 deg) the iteration lands on the fast part of the
  // first lobe's return, so the 1 s zeroing range would hold the first steer itself, and
  // "zeroing" would subtract its mean from every channel. The range exists to lie before the
  // steer: when the steering has already moved by the BOS threshold between the first
  // exceedance and the instant the iteration finds (or no instant holds), the range ends at the
  // first exceedance instead, and the run says so.
  const size_t n = t_s.size();
  size_t i_first = n;
  for (size_t i = 0; i < n && !std::isfinite(e.zeroing_end_s); ++i) {
    if (!(std::abs(rate[i]) > config.rate_threshold_deg_per_s)) continue;
    if (i_first == n) i_first = i;
    if (t_s[i] + config.rate_hold_s > t_s.back()) break;
    bool held = true;
    for (size_t j = i; j < n && t_s[j] <= t_s[i] + config.rate_hold_s; ++j) {
      if (!(std::abs(rate[j]) > config.rate_threshold_deg_per_s)) {
        held = false;
        break;
      }
    }
    if (held) e.zeroing_end_s = t_s[i];
  }
  if (i_first == n) {
    e.error = "the steering rate never exceeds the threshold";
    return e;
  }
  const size_t i_held =
      std::isfinite(e.zeroing_end_s) ? FirstIndexAtOrAfter(t_s, e.zeroing_end_s) : n;
  const auto [lowest, highest] = std::minmax_element(steer_filtered_deg.begin() + i_first,
                                                     steer_filtered_deg.begin() + i_held);
  if (i_held == n || *highest - *lowest >= config.bos_threshold_deg) {
    e.zeroing_end_s = t_s[i_first];
    e.rate_hold_met = false;
  }
  const double offset =
      MeanOver(t_s, steer_filtered_deg, e.zeroing_end_s - config.zeroing_s, e.zeroing_end_s);
  const std::vector<double> zeroed = Minus(steer_filtered_deg, offset);
  const size_t i0 = FirstIndexAtOrAfter(t_s, e.zeroing_end_s);
  size_t i_bos = n;
  for (size_t i = i0; i < n; ++i) {
    if (std::abs(zeroed[i]) >= config.bos_threshold_deg) {
      i_bos = i;
      break;
    }
  }
  if (i_bos == n) {
    e.error = "the steering never reaches the BOS threshold";
    return e;
  }
  e.direction = zeroed[i_bos] > 0.0 ? 1 : -1;
  const std::vector<double> d = Scaled(zeroed, e.direction);
  e.bos_s = i_bos == 0 ? t_s[0] : FirstCrossing(t_s, d, config.bos_threshold_deg, true, i_bos);
  e.reversal_s = FirstCrossing(t_s, d, 0.0, false, i_bos);
  if (!std::isfinite(e.reversal_s)) {
    e.error = "the steering never reverses";
    return e;
  }
  const size_t i_rev = FirstIndexAtOrAfter(t_s, e.reversal_s);
  size_t i_lobe = n;
  for (size_t i = i_rev; i < n; ++i) {
    if (d[i] <= -config.bos_threshold_deg) {
      i_lobe = i;
      break;
    }
  }
  if (i_lobe == n) {
    e.error = "the reversed steer never reaches the BOS threshold";
    return e;
  }
  e.cos_s = FirstCrossing(t_s, d, 0.0, true, i_lobe);
  if (!std::isfinite(e.cos_s)) {
    e.cos_s = FirstCrossing(t_s, d, -config.cos_tolerance_deg, true, i_lobe);
  }
  if (!std::isfinite(e.cos_s)) {
    e.error = "the steering never returns to zero after the dwell";
    return e;
  }
  e.ok = true;
  return e;
}

YawRatePeak FirstYawRatePeakAfterReversal(const std::vector<double>& t_s,
                                          const std::vector<double>& yaw_rate, double reversal_s,
                                          int direction) {
  YawRatePeak peak;
  const size_t n = t_s.size();
  const size_t i0 = FirstIndexAtOrAfter(t_s, reversal_s);
  const auto s = [&](size_t i) { return -direction * yaw_rate[i]; };
  for (size_t i = std::max<size_t>(i0, 1); i + 1 < n; ++i) {
    if (s(i) > 0.0 && s(i) >= s(i - 1) && s(i) > s(i + 1)) {
      peak.found = peak.local = true;
      peak.t_s = t_s[i];
      peak.value = s(i);
      return peak;
    }
  }
  for (size_t i = i0; i < n; ++i) {
    if (s(i) > 0.0 && (!peak.found || s(i) > peak.value)) {
      peak.found = true;
      peak.t_s = t_s[i];
      peak.value = s(i);
    }
  }
  return peak;
}

Fmvss126Figures EvaluateSineWithDwell(const Fmvss126Signals& signals, double amplitude_multiple,
                                      const Fmvss126Config& config) {
  Fmvss126Figures f;
  f.displacement_applies = amplitude_multiple >= config.displacement_from_multiple - 1e-9;
  const std::vector<double>& t = signals.t_s;
  if (t.size() < 3) {
    f.note = "too few samples";
    return f;
  }
  const double fs = SampleRateHz(t);
  const std::vector<double> steer =
      ZeroPhaseButterworth(signals.steer_sw_deg, fs, config.steer_cutoff_hz, config.filter_order);
  std::vector<double> yaw = ZeroPhaseButterworth(signals.yaw_rate_degps, fs,
                                                 config.response_cutoff_hz, config.filter_order);
  std::vector<double> ay =
      ZeroPhaseButterworth(signals.ay_mps2, fs, config.response_cutoff_hz, config.filter_order);
  f.events = DetectEvents(t, steer, config);
  if (!f.events.ok) {
    f.note = f.events.error;
    return f;
  }
  const Fmvss126Events& e = f.events;
  if (!e.rate_hold_met) {
    AppendNote(&f, "the steering rate does not hold " +
                       FixedOrDash(config.rate_threshold_deg_per_s, 0) + " deg/s for " +
                       FixedOrDash(1e3 * config.rate_hold_s, 0) +
                       " ms at the start of steer (a sine holds it only above " +
                       FixedOrDash(MinAmplitudeHoldingRateDeg(config), 1) +
                       " deg): the zeroing range ends at the first exceedance");
  }
  const double z0 = e.zeroing_end_s - config.zeroing_s, z1 = e.zeroing_end_s;
  yaw = Minus(yaw, MeanOver(t, yaw, z0, z1));
  ay = Minus(ay, MeanOver(t, ay, z0, z1));

  f.peak = FirstYawRatePeakAfterReversal(t, yaw, e.reversal_s, e.direction);
  f.yaw_rate_1000_degps = -e.direction * InterpolateAt(t, yaw, e.cos_s + 1.0);
  f.yaw_rate_1750_degps = -e.direction * InterpolateAt(t, yaw, e.cos_s + 1.75);
  if (f.peak.found) {
    f.ratio_1000 = f.yaw_rate_1000_degps / f.peak.value;
    f.ratio_1750 = f.yaw_rate_1750_degps / f.peak.value;
  }

  // Lateral displacement: velocity and displacement zero at BOS, trapezoidal integration.
  const double t_end = e.bos_s + config.displacement_time_s;
  if (t_end <= t.back()) {
    double t_prev = e.bos_s, a_prev = InterpolateAt(t, ay, e.bos_s);
    double velocity = 0.0, displacement = 0.0;
    for (size_t i = FirstIndexAtOrAfter(t, e.bos_s); i < t.size() && t_prev < t_end; ++i) {
      const double t_next = std::min(t[i], t_end);
      if (t_next <= t_prev) continue;
      const double a_next = t_next == t[i] ? ay[i] : InterpolateAt(t, ay, t_next);
      const double h = t_next - t_prev;
      const double velocity_next = velocity + 0.5 * h * (a_prev + a_next);
      displacement += 0.5 * h * (velocity + velocity_next);
      velocity = velocity_next;
      t_prev = t_next;
      a_prev = a_next;
    }
    f.lateral_displacement_m = e.direction * displacement;
    if (signals.y_m.size() == t.size()) {
      f.ground_lateral_displacement_m = e.direction * (InterpolateAt(t, signals.y_m, t_end) -
                                                       InterpolateAt(t, signals.y_m, e.bos_s));
    }
  }

  if (signals.beta_rad.size() == t.size()) {
    f.peak_abs_beta_rad = 0.0;
    for (double b : signals.beta_rad) {
      f.peak_abs_beta_rad = std::max(f.peak_abs_beta_rad, std::abs(b));  // NaN-safe: a NaN is
    }                                                                    // never the max here
  }
  Judge(config, &f);
  if (!f.peak.found) {
    f.note = "no yaw-rate peak in the reversed direction";
  } else if (!f.pass_peak) {
    f.note = "the first yaw-rate peak after the reversal is below the minimum peak";
  } else if (!f.peak.local) {
    f.note = "no local yaw-rate peak after the reversal: the largest value was used";
  }
  if (!std::isfinite(f.ratio_1750)) {
    AppendNote(&f, "record ends before COS + 1.75 s");
  }
  if (!f.pass_spin) AppendNote(&f, SpinNote(f, config));
  return f;
}

SisFigures EvaluateSlowlyIncreasingSteer(const Fmvss126Signals& signals, const Fmvss126Config& c,
                                         double gravity_mps2, const std::vector<double>& vx_mps) {
  SisFigures f;
  const std::vector<double>& t = signals.t_s;
  if (t.size() < 3) {
    f.error = "too few samples";
    return f;
  }
  const double fs = SampleRateHz(t);
  std::vector<double> steer =
      ZeroPhaseButterworth(signals.steer_sw_deg, fs, c.steer_cutoff_hz, c.filter_order);
  std::vector<double> ay =
      ZeroPhaseButterworth(signals.ay_mps2, fs, c.response_cutoff_hz, c.filter_order);
  // Zeroed over the static time before the ramp.
  const double z0 = std::max(t.front(), c.sis_start_s - c.zeroing_s);
  steer = Minus(steer, MeanOver(t, steer, z0, c.sis_start_s));
  ay = Minus(ay, MeanOver(t, ay, z0, c.sis_start_s));
  f.direction = steer.back() >= 0.0 ? 1 : -1;
  const double low = c.regression_low_g * gravity_mps2;
  const double high = c.regression_high_g * gravity_mps2;
  std::vector<double> x, y;
  for (size_t i = 0; i < t.size(); ++i) {
    if (t[i] < c.sis_start_s) continue;
    if (std::abs(ay[i]) > high) {
      f.window_to_s = t[i];
      break;
    }
    if (std::abs(ay[i]) >= low && ay[i] * f.direction > 0.0) {
      if (x.empty()) f.window_from_s = t[i];
      x.push_back(steer[i]);
      y.push_back(ay[i]);
      if (i < vx_mps.size()) {
        const double v_kmh = vx_mps[i] * 3.6;
        f.min_speed_kmh = std::isfinite(f.min_speed_kmh) ? std::min(f.min_speed_kmh, v_kmh) : v_kmh;
        f.max_speed_kmh = std::isfinite(f.max_speed_kmh) ? std::max(f.max_speed_kmh, v_kmh) : v_kmh;
      }
    }
  }
  if (!std::isfinite(f.window_to_s)) {
    f.error = "|ay| never exceeds the regression window's upper end";
    return f;
  }
  f.fit = FitLine(x, y);
  if (f.fit.n < 10 || !std::isfinite(f.fit.slope) || f.fit.slope == 0.0) {
    f.error = "too few samples in the regression window";
    return f;
  }
  const double a = (f.direction * c.target_g * gravity_mps2 - f.fit.intercept) / f.fit.slope;
  f.a_deg = RoundTo(std::abs(a), 0.1);
  f.ok = true;
  return f;
}

std::vector<SwdAmplitude> SwdAmplitudes(double a_deg, const Fmvss126Config& config) {
  std::vector<SwdAmplitude> out;
  if (!(a_deg > 0.0)) return out;
  const double final_deg =
      std::min(std::max(config.last_multiple * a_deg, config.min_final_amplitude_deg),
               config.max_amplitude_deg);
  for (int k = 0;; ++k) {
    const double m = config.first_multiple + k * config.multiple_step;
    if (m * a_deg > final_deg + 1e-9) break;
    out.push_back({m, m * a_deg});
  }
  if (out.empty() || out.back().amplitude_deg < final_deg - 1e-9) {
    out.push_back({final_deg / a_deg, final_deg});
  }
  return out;
}

Scenario IncreasingSteerScenario(const Scenario& base, double speed_kmh, double start_s,
                                 double signed_rate_deg_per_s, double max_steer_deg,
                                 double log_dt_s) {
  Scenario s = base;
  s.initial_speed_mps = speed_kmh / 3.6;
  s.steering = SteeringProfile();
  s.steering.kind = SteeringProfile::Kind::kIncreasing;
  s.steering.start_s = start_s;
  s.steering.rate_deg_per_s = signed_rate_deg_per_s;
  s.steering.amplitude_deg = max_steer_deg;
  s.duration_s = start_s + max_steer_deg / std::abs(signed_rate_deg_per_s) + 0.5;
  s.log_dt_s = log_dt_s;
  s.score_from_s = start_s;
  s.drive_torque_Nm = 0.0;
  return s;
}

Scenario SlowlyIncreasingSteerScenario(const Scenario& base, int direction,
                                       const Fmvss126Config& config) {
  Scenario s = IncreasingSteerScenario(base, config.speed_kmh, config.sis_start_s,
                                       direction * config.sis_rate_deg_per_s,
                                       config.sis_max_steer_deg, config.log_dt_s);
  s.name = std::string("fmvss126_sis_") + DirectionName(direction);
  s.description = "FMVSS 126 slowly increasing steer, speed held";
  return s;
}

Scenario SineWithDwellScenario(const Scenario& base, double signed_amplitude_deg,
                               const Fmvss126Config& config) {
  Scenario s = base;
  s.name =
      fmt::format("fmvss126_swd_{}_{:.1f}deg", DirectionName(signed_amplitude_deg < 0 ? -1 : 1),
                  std::abs(signed_amplitude_deg));
  s.description = "FMVSS 126 sine with dwell, coasting";
  s.initial_speed_mps = config.speed_kmh / 3.6;
  s.steering = SteeringProfile();
  s.steering.kind = SteeringProfile::Kind::kSineWithDwell;
  s.steering.start_s = config.swd_start_s;
  s.steering.amplitude_deg = signed_amplitude_deg;
  s.steering.frequency_hz = config.frequency_hz;
  s.steering.dwell_s = config.dwell_s;
  s.duration_s =
      config.swd_start_s + 1.0 / config.frequency_hz + config.dwell_s + config.swd_after_cos_s;
  s.log_dt_s = config.log_dt_s;
  s.score_from_s = config.swd_start_s;
  s.drive_torque_Nm = 0.0;
  return s;
}

SisRun RunSlowlyIncreasingSteer(const Scenario& base, const ControllerSpec& spec, int direction,
                                const Fmvss126Config& config) {
  const Scenario s = SlowlyIncreasingSteerScenario(base, direction, config);
  ProfileDriver driver;
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  options.driver = &driver;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  const SimulationResult r = Simulate(s, controller.get(), options);
  SisRun run;
  run.status = r.status;
  run.message = r.message;
  std::vector<double> vx;
  for (const TraceRow& row : r.trace) vx.push_back(row.vx_mps);
  run.figures =
      EvaluateSlowlyIncreasingSteer(SignalsFromTrace(r.trace), config, s.Plant().gravity_mps2, vx);
  run.figures.direction = direction;
  return run;
}

SwdRun RunSineWithDwell(const Scenario& base, const ControllerSpec& spec, double multiple,
                        double amplitude_deg, int direction, const Fmvss126Config& config,
                        bool keep_trace) {
  const Scenario s = SineWithDwellScenario(base, direction * amplitude_deg, config);
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  SimulationResult r = Simulate(s, controller.get(), options);
  SwdRun run;
  run.direction = direction;
  run.multiple = multiple;
  run.amplitude_deg = amplitude_deg;
  run.status = r.status;
  run.message = r.message;
  run.metrics = r.metrics;
  run.figures = EvaluateSineWithDwell(SignalsFromTrace(r.trace), multiple, config);
  // The metrics see every plant step (the trace every 5 ms): the spin check takes the larger.
  Fmvss126Figures& f = run.figures;
  if (f.events.ok && std::isfinite(r.metrics.peak_abs_beta_rad) &&
      !(r.metrics.peak_abs_beta_rad <= f.peak_abs_beta_rad)) {
    const bool was_spin_free = f.pass_spin;
    f.peak_abs_beta_rad = r.metrics.peak_abs_beta_rad;
    Judge(config, &f);
    if (was_spin_free && !f.pass_spin) AppendNote(&f, SpinNote(f, config));
  }
  if (r.status != RunStatus::kCompleted) {
    run.figures.pass = false;
    run.figures.note = std::string(RunStatusName(r.status)) + ": " + r.message +
                       (run.figures.note.empty() ? "" : "; " + run.figures.note);
  }
  if (keep_trace) run.trace = std::move(r.trace);
  return run;
}

int Fmvss126Result::passed() const {
  int n = 0;
  for (const SwdRun& r : runs) n += r.figures.pass ? 1 : 0;
  return n;
}

int Fmvss126Result::failed() const { return static_cast<int>(runs.size()) - passed(); }

std::string SwdFailureReason(const SwdRun& run, const Fmvss126Config& config) {
  const Fmvss126Figures& f = run.figures;
  if (f.pass && run.status == RunStatus::kCompleted) return "";
  std::vector<std::string> reasons;
  if (run.status != RunStatus::kCompleted) {
    reasons.push_back(std::string(RunStatusName(run.status)) +
                      (run.message.empty() ? "" : ": " + run.message));
  }
  if (!f.events.ok) {
    reasons.push_back(f.events.error.empty() ? std::string("no steering events") : f.events.error);
  } else {
    if (!f.pass_spin) reasons.push_back(SpinNote(f, config));
    if (!f.pass_peak) {
      if (f.peak.found) {
        reasons.push_back(fmt::format(
            "no yaw-rate peak in the reversed direction (largest {:.2g} deg/s < {:.1f} deg/s)",
            f.peak.value, config.min_peak_degps));
      } else {
        reasons.push_back("no yaw-rate peak in the reversed direction");
      }
    } else {
      const struct {
        bool pass;
        double ratio, limit;
        const char* at;
      } ratios[] = {{f.pass_1000, f.ratio_1000, config.ratio_1000_max, "1.000"},
                    {f.pass_1750, f.ratio_1750, config.ratio_1750_max, "1.750"}};
      for (const auto& r : ratios) {
        if (r.pass) continue;
        reasons.push_back(std::isfinite(r.ratio)
                              ? fmt::format("|r(COS+{})| = {:.1f} % > {:.0f} %", r.at,
                                            100.0 * std::abs(r.ratio), 100.0 * r.limit)
                              : fmt::format("no yaw rate at COS+{}", r.at));
      }
    }
    if (!f.pass_displacement) {
      reasons.push_back(fmt::format("lateral displacement {} m < {:.2f} m",
                                    FixedOrDash(f.lateral_displacement_m, 2),
                                    config.displacement_min_m));
    }
  }
  std::string out;
  for (const std::string& r : reasons) out += (out.empty() ? "" : "; ") + r;
  return out.empty() ? "failed" : out;
}

Fmvss126Failure Fmvss126Result::first_failure() const {
  Fmvss126Failure failure;
  if (!std::isfinite(a_deg)) {
    failure.any = true;
    failure.reason = "A not determined" + (error.empty() ? std::string() : ": " + error);
    return failure;
  }
  const std::vector<SwdAmplitude> series = SwdAmplitudes(a_deg, config);
  if (series.empty()) {
    failure.any = true;
    failure.reason = "no amplitude series";
    return failure;
  }
  for (const SwdAmplitude& amplitude : series) {
    for (int direction : {-1, 1}) {
      const SwdRun* found = nullptr;
      for (const SwdRun& r : runs) {
        if (r.direction == direction && std::abs(r.amplitude_deg - amplitude.amplitude_deg) <=
                                            1e-6 * std::max(1.0, amplitude.amplitude_deg)) {
          found = &r;
          break;
        }
      }
      if (found != nullptr && found->figures.pass && found->status == RunStatus::kCompleted) {
        continue;
      }
      failure.any = true;
      failure.direction = direction;
      failure.multiple = amplitude.multiple;
      failure.amplitude_deg = amplitude.amplitude_deg;
      failure.reason = found == nullptr ? "run missing" : SwdFailureReason(*found, config);
      return failure;
    }
  }
  return failure;
}

bool Fmvss126Result::compliant() const { return !first_failure().any; }

std::string Fmvss126VerdictText(const Fmvss126Result& res) {
  const Fmvss126Failure f = res.first_failure();
  if (!f.any) return "COMPLIANT";
  if (f.direction == 0) return "NOT COMPLIANT (" + f.reason + ")";
  return fmt::format("NOT COMPLIANT (first failure: {:.2f}A {}, {:.1f} deg: {})", f.multiple,
                     DirectionName(f.direction), f.amplitude_deg, f.reason);
}

double CombineA(const SisRun& left, const SisRun& right, std::string* error) {
  for (const SisRun* r : {&left, &right}) {
    if (!r->figures.ok) {
      if (error) {
        *error = std::string("slowly increasing steer ") + DirectionName(r->figures.direction) +
                 ": " + r->figures.error;
      }
      return NAN;
    }
  }
  return RoundTo(0.5 * (left.figures.a_deg + right.figures.a_deg), 0.1);
}

std::string Fmvss126RunsCsv(const std::vector<Fmvss126Result>& results) {
  std::string out =
      "controller,a_deg,direction,amplitude_multiple,amplitude_sw_deg,status,bos_s,cos_s,"
      "yaw_rate_peak_degps,yaw_rate_peak_t_s,peak_is_local,yaw_rate_cos_1000_degps,"
      "yaw_rate_cos_1750_degps,ratio_1000_pct,ratio_1750_pct,lateral_displacement_m,"
      "ground_lateral_displacement_m,displacement_applies,pass_1000,pass_1750,"
      "pass_displacement,verdict,note\n";
  for (const Fmvss126Result& res : results) {
    for (const SwdRun& r : res.runs) {
      const Fmvss126Figures& f = r.figures;
      std::string note = f.note;
      for (char& ch : note) {
        if (ch == ',' || ch == '\n') ch = ';';
      }
      out += res.controller + "," + FormatCsvNumber(res.a_deg) + "," + DirectionName(r.direction) +
             "," + FormatCsvNumber(r.multiple) + "," + FormatCsvNumber(r.amplitude_deg) + "," +
             RunStatusName(r.status) + "," + FormatCsvNumber(f.events.bos_s) + "," +
             FormatCsvNumber(f.events.cos_s) + "," + FormatCsvNumber(f.peak.value) + "," +
             FormatCsvNumber(f.peak.t_s) + "," + (f.peak.local ? "1" : "0") + "," +
             FormatCsvNumber(f.yaw_rate_1000_degps) + "," + FormatCsvNumber(f.yaw_rate_1750_degps) +
             "," + FormatCsvNumber(100.0 * f.ratio_1000) + "," +
             FormatCsvNumber(100.0 * f.ratio_1750) + "," +
             FormatCsvNumber(f.lateral_displacement_m) + "," +
             FormatCsvNumber(f.ground_lateral_displacement_m) + "," +
             (f.displacement_applies ? "1" : "0") + "," + (f.pass_1000 ? "1" : "0") + "," +
             (f.pass_1750 ? "1" : "0") + "," + (f.pass_displacement ? "1" : "0") + "," +
             (f.pass ? "PASS" : "FAIL") + "," + note + "\n";
    }
  }
  return out;
}

std::string Fmvss126RunsMarkdown(const Fmvss126Result& res, const Fmvss126Config& config) {
  Table runs({{"direction"},
              {"amplitude (xA)", Align::kRight},
              {"amplitude (deg)", Align::kRight},
              {"status"},
              {"BOS (s)", Align::kRight},
              {"COS (s)", Align::kRight},
              {"peak r (deg/s)", Align::kRight},
              {"r(COS+1.000) %", Align::kRight},
              {"r(COS+1.750) %", Align::kRight},
              {"lat. disp. (m)", Align::kRight},
              {"ground Y (m)", Align::kRight},
              {"peak abs beta (deg)", Align::kRight},
              {"verdict"},
              {"note"}});
  for (const SwdRun& r : res.runs) {
    const Fmvss126Figures& f = r.figures;
    const std::string mark_1000 = f.pass_1000 ? "" : " **x**";
    const std::string mark_1750 = f.pass_1750 ? "" : " **x**";
    const std::string disp =
        f.displacement_applies
            ? FixedOrDash(f.lateral_displacement_m, 2) + (f.pass_displacement ? "" : " **x**")
            : "(" + FixedOrDash(f.lateral_displacement_m, 2) + ")";
    runs.Row({DirectionName(r.direction), FixedOrDash(r.multiple, 2),
              FixedOrDash(r.amplitude_deg, 1), RunStatusName(r.status),
              FixedOrDash(f.events.bos_s, 3), FixedOrDash(f.events.cos_s, 3),
              FixedOrDash(f.peak.value, 2), FixedOrDash(100.0 * f.ratio_1000, 1) + mark_1000,
              FixedOrDash(100.0 * f.ratio_1750, 1) + mark_1750, disp,
              FixedOrDash(f.ground_lateral_displacement_m, 2),
              FixedOrDash(f.peak_abs_beta_rad * kRadToDeg, 1) + (f.pass_spin ? "" : " **x**"),
              f.pass ? "PASS" : "**FAIL**", MarkdownCell(f.note)});
  }
  std::string out = runs.Markdown();
  out += fmt::format(
      "\n{} runs: {} PASS, {} FAIL (criteria: |r(COS+1.000)| <= {:.0f} %, |r(COS+1.750)| "
      "<= {:.0f} % of the first peak after the reversal, which must exist; displacement "
      ">= {:.2f} m at BOS + {:.2f} s from {:.0f}A, parenthesised displacements are not "
      "assessed; no spin: peak |beta| < {:.0f} deg).\n",
      res.runs.size(), res.passed(), res.failed(), 100.0 * config.ratio_1000_max,
      100.0 * config.ratio_1750_max, config.displacement_min_m, config.displacement_time_s,
      config.displacement_from_multiple, config.spin_beta_deg);
  out += "\nVerdict: **" + Fmvss126VerdictText(res) +
         "** (every run from 1.5A in 0.5A steps up to the larger of 6.5A and 270 deg, 300 deg "
         "cap, in both directions, must exist and pass).\n";
  return out;
}

std::string Fmvss126SisMarkdown(const std::vector<Fmvss126Result>& results) {
  std::string out =
      "| controller | direction | status | A (deg) | slope (m/s^2/deg) | intercept (m/s^2) | R^2 "
      "| samples | window (s) | speed (km/h) |\n|---|---|---|---:|---:|---:|---:|---:|---|---|\n";
  for (const Fmvss126Result& res : results) {
    for (const SisRun& r : res.sis) {
      const SisFigures& f = r.figures;
      out += "| " + res.controller + " | " + DirectionName(f.direction) + " | " +
             RunStatusName(r.status) + " | " +
             (f.ok ? FixedOrDash(f.a_deg, 1) : "- (" + f.error + ")") + " | " +
             FixedOrDash(f.fit.slope, 4) + " | " + FixedOrDash(f.fit.intercept, 4) + " | " +
             FixedOrDash(f.fit.r_squared, 5) + " | " + std::to_string(f.fit.n) + " | " +
             FixedOrDash(f.window_from_s, 2) + " - " + FixedOrDash(f.window_to_s, 2) + " | " +
             FixedOrDash(f.min_speed_kmh, 2) + " - " + FixedOrDash(f.max_speed_kmh, 2) + " |\n";
    }
    out += "| " + res.controller + " | **A** | | **" + FixedOrDash(res.a_deg, 1) +
           "** | | | | | | |\n";
  }
  return out;
}

}  // namespace yawlab
