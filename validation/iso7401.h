// ISO 7401 lateral transient response (step steer) and ISO 4138 steady-state circular driving
// (the constant-speed method with a slowly increasing steer), docs/validation.md, "ISO 7401 and ISO
// 4138".
//
// ISO 7401 step steer, for a response y(t) (yaw rate, lateral acceleration) to the steering-wheel
// angle delta_H(t), as implemented:
//   t_0        the instant delta_H first reaches 50 % of its steady-state value (interpolated);
//              every time below is measured from t_0
//   y_ss       the steady-state response: the mean of y over the steady window (the last
//              steady_window_s of the hold); delta_H,ss likewise
//   T_y        response time: y first reaches 90 % of y_ss, minus t_0 (interpolated)
//   T_max      peak response time: the first local maximum of y (in the direction of y_ss) after
//              t_0 that exceeds y_ss, minus t_0; none (and overshoot 0) for a response that
//              never exceeds its steady state
//   overshoot  (y_max - y_ss) / y_ss
//   gain       y_ss / delta_H,ss (yaw rate: (deg/s)/deg = 1/s; ay: (m/s^2)/deg)
// The test: 80 km/h, a steering-wheel ramp in 0.1 s (10-90 % in 0.08 s; the standard asks for no
// more than 0.15 s) to the angle that gives a steady-state ay of 4 m/s^2 (the standard's
// preferred level), held for 10 s. The angle starts from the ISO 4138 ramp's angle at 4 m/s^2 and
// is corrected (scaled by 4 / ay_ss, then by the secant through the last two runs) until ay_ss is
// within 0.05 m/s^2 (at most 6 runs; the last one is reported).
// Simplification: the standard keeps the throttle constant; we hold the speed with the PI speed
// holder (validation/driver_model.h), so the steady state is at the test speed.
//
// ISO 4138, constant-speed method, continuous slowly increasing steer, as implemented: 80 km/h
// held by the speed holder, steering ramped at 0.5 deg/s (quasi-steady); the steering-wheel
// angle gradient d(delta_H)/d(a_y) is the slope of the least-squares line of delta_H against ay
// over 1 m/s^2 <= |ay| <= 4 m/s^2 (the linear range), and the understeer gradient is
//   U = (d(delta_H)/d(a_y)) / i_s - l / v^2        (rad per m/s^2; reported in deg/g)
// where l / v^2 is the gradient of the Ackermann angle l / R = l * a_y / v^2 at constant speed
// (v: the mean speed over the window, i_s: the steering ratio of the nominal vehicle). delta_H is
// the driver's steering-wheel angle, so an active AFS correction counts as part of the vehicle.
// No filtering: the simulated signals are noise-free.
#pragma once

#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "validation/signal.h"

namespace yawlab {

struct StepResponseMetrics {
  bool ok = false;
  std::string error;
  double t0_s = NAN;
  double steady_input = NAN;
  double steady_value = NAN;
  double gain = NAN;
  double response_time_s = NAN;
  double peak_time_s = NAN;  // NaN: the response never exceeds its steady state
  double peak_value = NAN;
  double overshoot = NAN;  // fraction (0.1 = 10 %); 0 without a peak
  // (mean over the steady window's second half - over its first half) / y_ss: how far from
  // settled the "steady state" still is (a slowly creeping response shows here).
  double steady_drift = NAN;
};
// The ISO 7401 figures of `response` to `input` (same time base); the steady state is the mean
// over [steady_from_s, steady_to_s].
StepResponseMetrics ComputeStepResponse(const std::vector<double>& t_s,
                                        const std::vector<double>& input,
                                        const std::vector<double>& response, double steady_from_s,
                                        double steady_to_s);

struct Iso7401Config {
  double speed_kmh = 80.0;
  double target_ay_mps2 = 4.0;
  double start_s = 1.0;
  double rise_s = 0.1;  // 0 to 100 % of the steering input
  double hold_s = 10.0;
  double steady_window_s = 1.0;
  double log_dt_s = 0.005;
  int direction = 1;  // +1 right
  double ay_tolerance_mps2 = 0.05;
  int max_runs = 6;
};

struct Iso7401Result {
  double amplitude_deg = NAN;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  StepResponseMetrics yaw_rate;  // yaw rate in deg/s
  StepResponseMetrics ay;        // m/s^2
  double steady_speed_kmh = NAN;
  int runs = 1;                 // step runs it took to reach the target ay
  std::vector<TraceRow> trace;  // kept only when asked for
};

Scenario StepSteerScenario(const Scenario& base, double signed_amplitude_deg,
                           const Iso7401Config& config);
// One step steer of `amplitude_deg` (magnitude; the direction is config.direction).
Iso7401Result RunStepSteer(const Scenario& base, const ControllerSpec& spec, double amplitude_deg,
                           const Iso7401Config& config, bool keep_trace);
// Step steers from `initial_amplitude_deg`, rescaled until the steady-state ay is
// config.target_ay_mps2 within config.ay_tolerance_mps2 (or config.max_runs); the last run.
Iso7401Result RunStepSteerAtTargetAy(const Scenario& base, const ControllerSpec& spec,
                                     double initial_amplitude_deg, const Iso7401Config& config,
                                     bool keep_trace);

struct Iso4138Config {
  double speed_kmh = 80.0;
  double rate_deg_per_s = 0.5;
  double start_s = 1.0;
  double max_steer_deg = 60.0;  // the ramp's end; the run ends 0.5 s later (the suite uses 2A)
  double fit_low_mps2 = 1.0;
  double fit_high_mps2 = 4.0;
  double log_dt_s = 0.01;
};

struct Iso4138Result {
  bool ok = false;
  std::string error;
  int direction = 1;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  LinearFit fit;  // steering-wheel angle (deg) against ay (m/s^2) over the window
  double mean_speed_mps = NAN;
  double steer_gradient_deg_per_g = NAN;       // d(delta_H)/d(a_y)
  double ackermann_gradient_deg_per_g = NAN;   // i_s * l / v^2, as a steering-wheel angle
  double understeer_gradient_deg_per_g = NAN;  // road-wheel degrees per g
  double steer_at_target_ay_deg = NAN;         // first reaching `target_ay_mps2` (for ISO 7401)
  double max_ay_mps2 = NAN;
  std::vector<TraceRow> trace;  // kept only when asked for
};

// The suite's ramp: `config` ended at twice the car's FMVSS 126 A (when A is finite), never beyond
// its own max_steer_deg.
Iso4138Config RampToTwiceA(Iso4138Config config, double a_deg);
Scenario SteadyStateRampScenario(const Scenario& base, int direction, const Iso4138Config& config);
// The understeer gradient from the ramp's trace; `target_ay_mps2` picks the steering angle the
// step steer uses.
Iso4138Result EvaluateSteadyStateRamp(const std::vector<TraceRow>& trace,
                                      const VehicleParamsd& nominal, int direction,
                                      const Iso4138Config& config, double target_ay_mps2);
Iso4138Result RunSteadyStateRamp(const Scenario& base, const ControllerSpec& spec, int direction,
                                 const Iso4138Config& config, double target_ay_mps2,
                                 bool keep_trace);

}  // namespace yawlab
