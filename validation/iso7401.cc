#include "validation/iso7401.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "model/units.h"
#include "validation/driver_model.h"
#include "validation/fmvss126.h"
#include "validation/signal.h"

namespace yawlab {
namespace {

double Mean(const std::vector<double>& t, const std::vector<double>& v, double from_s, double to_s,
            int* n_out) {
  const double mean = MeanOver(t, v, from_s, to_s, n_out);
  return *n_out > 0 ? mean : NAN;
}
}  // namespace

StepResponseMetrics ComputeStepResponse(const std::vector<double>& t_s,
                                        const std::vector<double>& input,
                                        const std::vector<double>& response, double steady_from_s,
                                        double steady_to_s) {
  StepResponseMetrics m;
  int n_in = 0, n_out = 0;
  m.steady_input = Mean(t_s, input, steady_from_s, steady_to_s, &n_in);
  m.steady_value = Mean(t_s, response, steady_from_s, steady_to_s, &n_out);
  if (n_in == 0 || n_out == 0) {
    m.error = "no samples in the steady-state window";
    return m;
  }
  if (m.steady_input == 0.0 || m.steady_value == 0.0) {
    m.error = "zero steady-state input or response";
    return m;
  }
  m.gain = m.steady_value / m.steady_input;
  const double mid_s = 0.5 * (steady_from_s + steady_to_s);
  int n_a = 0, n_b = 0;
  const double first_half = Mean(t_s, response, steady_from_s, mid_s, &n_a);
  const double second_half = Mean(t_s, response, mid_s, steady_to_s, &n_b);
  m.steady_drift = (second_half - first_half) / m.steady_value;
  // Work on the signals turned positive.
  const double in_sign = m.steady_input > 0 ? 1.0 : -1.0;
  const double out_sign = m.steady_value > 0 ? 1.0 : -1.0;
  std::vector<double> u(input.size()), y(response.size());
  for (size_t i = 0; i < u.size(); ++i) u[i] = in_sign * input[i];
  for (size_t i = 0; i < y.size(); ++i) y[i] = out_sign * response[i];
  const double u_ss = std::abs(m.steady_input), y_ss = std::abs(m.steady_value);
  m.t0_s = FirstCrossing(t_s, u, 0.5 * u_ss, true);
  if (!std::isfinite(m.t0_s)) {
    m.error = "the input never reaches 50 % of its steady state";
    return m;
  }
  const size_t i0 =
      static_cast<size_t>(std::lower_bound(t_s.begin(), t_s.end(), m.t0_s) - t_s.begin());
  const double t90 = FirstCrossing(t_s, y, 0.9 * y_ss, true, i0);
  m.response_time_s = t90 - m.t0_s;
  m.overshoot = 0.0;
  for (size_t i = std::max<size_t>(i0, 1); i + 1 < y.size(); ++i) {
    if (y[i] > y_ss && y[i] >= y[i - 1] && y[i] > y[i + 1]) {
      m.peak_time_s = t_s[i] - m.t0_s;
      m.peak_value = out_sign * y[i];
      m.overshoot = (y[i] - y_ss) / y_ss;
      break;
    }
  }
  m.ok = std::isfinite(m.response_time_s);
  if (!m.ok) m.error = "the response never reaches 90 % of its steady state";
  return m;
}

Scenario StepSteerScenario(const Scenario& base, double signed_amplitude_deg,
                           const Iso7401Config& config) {
  Scenario s = base;
  s.name = fmt::format("iso7401_step_{:.1f}deg", signed_amplitude_deg);
  s.description = "ISO 7401 step steer, speed held";
  s.initial_speed_mps = config.speed_kmh / 3.6;
  s.steering = SteeringProfile();
  s.steering.kind = SteeringProfile::Kind::kStep;
  s.steering.start_s = config.start_s;
  s.steering.amplitude_deg = signed_amplitude_deg;
  s.steering.rate_deg_per_s =
      config.rise_s > 0.0 ? std::abs(signed_amplitude_deg) / config.rise_s : 0.0;
  s.duration_s = config.start_s + config.rise_s + config.hold_s;
  s.log_dt_s = config.log_dt_s;
  s.score_from_s = config.start_s;
  s.drive_torque_Nm = 0.0;
  return s;
}

Iso7401Result RunStepSteer(const Scenario& base, const ControllerSpec& spec, double amplitude_deg,
                           const Iso7401Config& config, bool keep_trace) {
  Iso7401Result out;
  out.amplitude_deg = amplitude_deg;
  const Scenario s = StepSteerScenario(base, config.direction * amplitude_deg, config);
  ProfileDriver driver;
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  options.driver = &driver;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  SimulationResult r = Simulate(s, controller.get(), options);
  out.status = r.status;
  out.message = r.message;
  std::vector<double> t, steer, yaw, ay, vx;
  for (const TraceRow& row : r.trace) {
    t.push_back(row.t_s);
    steer.push_back(row.steer_sw_deg);
    yaw.push_back(row.yaw_rate_radps * kRadToDeg);
    ay.push_back(row.ay_mps2);
    vx.push_back(row.vx_mps * 3.6);
  }
  const double to = s.duration_s, from = to - config.steady_window_s;
  out.yaw_rate = ComputeStepResponse(t, steer, yaw, from, to);
  out.ay = ComputeStepResponse(t, steer, ay, from, to);
  int n = 0;
  out.steady_speed_kmh = Mean(t, vx, from, to, &n);
  if (r.status != RunStatus::kCompleted) {
    out.yaw_rate.ok = out.ay.ok = false;
    out.yaw_rate.error = out.ay.error = std::string(RunStatusName(r.status)) + ": " + r.message;
  }
  if (keep_trace) out.trace = std::move(r.trace);
  return out;
}

Iso7401Result RunStepSteerAtTargetAy(const Scenario& base, const ControllerSpec& spec,
                                     double initial_amplitude_deg, const Iso7401Config& config,
                                     bool keep_trace) {
  // Proportional scaling for the second run, then the secant through the last two runs (the
  // steady-state gain need not be linear in the angle).
  double amplitude = initial_amplitude_deg;
  double previous_amplitude = NAN, previous_ay = NAN;
  Iso7401Result r;
  for (int run = 1; run <= config.max_runs; ++run) {
    r = RunStepSteer(base, spec, amplitude, config, keep_trace);
    r.runs = run;
    const double ay_ss = std::abs(r.ay.steady_value);
    if (r.status != RunStatus::kCompleted || !(ay_ss > 0.0)) break;
    if (std::abs(ay_ss - config.target_ay_mps2) <= config.ay_tolerance_mps2) break;
    double next = amplitude * config.target_ay_mps2 / ay_ss;
    if (std::isfinite(previous_ay) && ay_ss != previous_ay) {
      next = amplitude + (config.target_ay_mps2 - ay_ss) * (amplitude - previous_amplitude) /
                             (ay_ss - previous_ay);
    }
    previous_amplitude = amplitude;
    previous_ay = ay_ss;
    amplitude = std::clamp(next, 0.5 * amplitude, 2.0 * amplitude);
  }
  return r;
}

Iso4138Config RampToTwiceA(Iso4138Config config, double a_deg) {
  if (std::isfinite(a_deg)) config.max_steer_deg = std::min(config.max_steer_deg, 2.0 * a_deg);
  return config;
}

Scenario SteadyStateRampScenario(const Scenario& base, int direction, const Iso4138Config& config) {
  Scenario s = IncreasingSteerScenario(base, config.speed_kmh, config.start_s,
                                       direction * config.rate_deg_per_s, config.max_steer_deg,
                                       config.log_dt_s);
  s.name = direction < 0 ? "iso4138_ramp_left" : "iso4138_ramp_right";
  s.description = "ISO 4138 constant speed, slowly increasing steer";
  return s;
}

Iso4138Result EvaluateSteadyStateRamp(const std::vector<TraceRow>& trace,
                                      const VehicleParamsd& nominal, int direction,
                                      const Iso4138Config& config, double target_ay_mps2) {
  Iso4138Result out;
  out.direction = direction;
  std::vector<double> steer, ay, t, signed_ay;
  double speed_sum = 0.0;
  bool above = false;
  out.max_ay_mps2 = 0.0;
  for (const TraceRow& row : trace) {
    const double a = direction * row.ay_mps2;
    out.max_ay_mps2 = std::max(out.max_ay_mps2, a);
    t.push_back(row.t_s);
    signed_ay.push_back(a);
    if (row.t_s < config.start_s || above) continue;
    if (a > config.fit_high_mps2) {
      above = true;  // the window ends where ay first leaves it upwards
      continue;
    }
    if (a >= config.fit_low_mps2) {
      steer.push_back(row.steer_sw_deg);
      ay.push_back(row.ay_mps2);
      speed_sum += row.vx_mps;
    }
  }
  const double t_target = FirstCrossing(t, signed_ay, target_ay_mps2, true);
  if (std::isfinite(t_target)) {
    std::vector<double> all_steer;
    for (const TraceRow& row : trace) all_steer.push_back(row.steer_sw_deg);
    out.steer_at_target_ay_deg = std::abs(InterpolateAt(t, all_steer, t_target));
  }
  if (!above) {
    out.error = "ay never leaves the fit window upwards";
    return out;
  }
  out.fit = FitLine(ay, steer);
  if (out.fit.n < 10 || !std::isfinite(out.fit.slope)) {
    out.error = "too few samples in the fit window";
    return out;
  }
  const double g = nominal.gravity_mps2;
  out.mean_speed_mps = speed_sum / out.fit.n;
  const double l = nominal.wheelbase_m();
  const double ackermann_rad_per_mps2 = l / (out.mean_speed_mps * out.mean_speed_mps);
  out.steer_gradient_deg_per_g = out.fit.slope * g;
  out.ackermann_gradient_deg_per_g =
      nominal.steering_ratio * ackermann_rad_per_mps2 * g * kRadToDeg;
  out.understeer_gradient_deg_per_g =
      (out.fit.slope / nominal.steering_ratio - ackermann_rad_per_mps2 * kRadToDeg) * g;
  out.ok = true;
  return out;
}

Iso4138Result RunSteadyStateRamp(const Scenario& base, const ControllerSpec& spec, int direction,
                                 const Iso4138Config& config, double target_ay_mps2,
                                 bool keep_trace) {
  const Scenario s = SteadyStateRampScenario(base, direction, config);
  ProfileDriver driver;
  SimulationOptions options;
  options.actuator_limits = spec.limits;
  options.driver = &driver;
  const std::unique_ptr<Controller> controller = MakeController(spec);
  SimulationResult r = Simulate(s, controller.get(), options);
  Iso4138Result out =
      EvaluateSteadyStateRamp(r.trace, s.vehicle, direction, config, target_ay_mps2);
  out.status = r.status;
  out.message = r.message;
  if (keep_trace) out.trace = std::move(r.trace);
  return out;
}

}  // namespace yawlab
