// FMVSS 126 (49 CFR 571.126) / UN GTR No. 8 electronic stability control test: the slowly
// increasing steer (SIS) that fixes the steering amplitude unit A, and the sine with dwell (SWD)
// series with its criteria (docs/validation.md, "FMVSS 126").
//
// What is implemented (section numbers of 571.126):
// - S7.6 SIS: 80 km/h held constant (a PI speed holder on the drive torque, validation/
//   driver_model.h: the standard holds speed here), steering ramped at 13.5 deg/s, one run per
//   direction (the standard's three repetitions per direction are identical in simulation).
//   A is the steering-wheel angle at |ay| = 0.3 g of the straight line fitted (least squares) to
//   filtered, zeroed ay against filtered, zeroed steering over the window 0.1 g <= |ay| <= 0.375 g
//   before |ay| first exceeds 0.375 g (the window of NHTSA's data processing, to our reading;
//   Fmvss126Config::regression_*). Each direction's A is rounded to 0.1 deg, A is their mean
//   magnitude rounded to 0.1 deg. SIS data are zeroed over the static time before the ramp.
// - S7.9 SWD: steering A_k * sin(2*pi*0.7 Hz * t) with a 500 ms dwell at the second peak
//   (SteeringProfile::kSineWithDwell), coasting (no drive torque) from 80 km/h; amplitudes 1.5A,
//   2A, ... in 0.5A steps up to the greater of 6.5A and 270 deg, the final run at that maximum;
//   300 deg when 6.5A exceeds 300 deg. Every amplitude left (counter-clockwise, first) and right.
// - S7.11 processing, applied to a trace sampled at 200 Hz (log_dt_s = 5 ms, the standard's
//   minimum rate): steering filtered by a 12-pole phaseless Butterworth low-pass at 10 Hz, yaw
//   rate and ay at 6 Hz (a 6th-order Butterworth run forward and backward; the ends are padded
//   with their first and last values); steering rate by central differences of the filtered
//   steering, smoothed by a centred 0.1 s running average; the zeroing range is the 1.0 s before
//   the first instant the |steering rate| exceeds 75 deg/s and stays above it for 200 ms (a sine
//   below 26.8 deg cannot at its start: when the instant found lies after the steer has moved 5
//   deg, the first exceedance, noted on the run); the mean over that range is subtracted from each
//   filtered channel. BOS: the filtered, zeroed steering first reaches 5 deg in magnitude after the
//   zeroing range (its sign gives the direction). The steering reversal: it first changes sign
//   after BOS. COS: after it has been at least 5 deg into the reversed direction, the steering
//   returns to zero (interpolated); if the filtered steering only approaches zero, the first time
//   it comes within 0.05 deg of it. The yaw-rate peak is the first local peak of the yaw rate in
//   the reversed direction after the reversal (S7.11.8), not the global maximum (a run without one
//   uses the largest value after the reversal and says so). The yaw rate at COS + 1.000 s and COS
//   + 1.750 s is interpolated. Lateral displacement: ay (filtered, zeroed) integrated twice from
//   BOS (velocity and displacement zero at BOS, trapezoidal rule), at BOS + 1.07 s, in the
//   direction of the initial steer (S7.11.9). The ground-frame Y displacement normal to the initial
//   heading is reported beside it for comparison; the criterion uses the double integral.
// - S5.2 criteria: |yaw rate at COS + 1.000 s| <= 35 % of the peak, |at COS + 1.750 s| <= 20 %;
//   lateral displacement >= 1.83 m (vehicles of GVWR <= 3500 kg) for amplitudes of 5A and above.
//   The ratios are recorded signed (negative: the yaw rate has crossed zero) but judged on their
//   magnitude: a yaw rate that has swung hard through zero to the other direction, or a car that
//   spins on in the direction of the first steer (a large negative ratio), is not stable.
//   Two more conditions, which the standard leaves to its ratios and a simulation must make
//   explicit: the first yaw-rate peak after the reversal must exist and reach min_peak_degps (a
//   smaller one is filter ripple; no peak: no ratio, a fail), and the car must not spin: peak
//   |beta| over the run below spin_beta_deg (the trace's sideslip, and in RunSineWithDwell the
//   simulator's metrics at the plant rate). Signals without a sideslip record cannot be checked for
//   a spin and fail. A run that ends early (the simulator's `spun` or `stopped`) fails.
// Simplifications: the trace's ay is the body-frame acceleration at the CG (vy_dot + vx*r), so no
// roll or sensor-placement correction (S7.11.3) is needed; sensor offsets are zero in simulation,
// so zeroing changes nothing measurable but is applied all the same; the A of each controller is
// measured with that controller active (the vehicle as tested); the standard's responsiveness and
// understeer (S5.3 and later amendments) checks are not evaluated.
#pragma once

#include <string>
#include <vector>

#include "control/io/controller_io.h"
#include "sim/scenario.h"
#include "sim/simulator.h"
#include "validation/signal.h"

namespace yawlab {

struct Fmvss126Config {
  double speed_kmh = 80.0;
  // Slowly increasing steer.
  double sis_rate_deg_per_s = 13.5;
  double sis_start_s = 1.0;
  double sis_max_steer_deg = 150.0;  // the ramp's end; the run ends 0.5 s later
  double target_g = 0.3;
  double regression_low_g = 0.1;
  double regression_high_g = 0.375;
  // Sine with dwell.
  double frequency_hz = 0.7;
  double dwell_s = 0.5;
  double swd_start_s = 1.0;      // >= zeroing_s: the zeroing range lies before the steer
  double swd_after_cos_s = 2.5;  // recorded after COS (COS + 1.75 s and the filter's edge)
  double first_multiple = 1.5;
  double multiple_step = 0.5;
  double last_multiple = 6.5;
  double min_final_amplitude_deg = 270.0;
  double max_amplitude_deg = 300.0;
  // Processing (S7.11).
  double log_dt_s = 0.005;
  double steer_cutoff_hz = 10.0;
  double response_cutoff_hz = 6.0;
  int filter_order = 6;  // per pass: 12 poles forward and backward
  double rate_threshold_deg_per_s = 75.0;
  double rate_hold_s = 0.2;
  double rate_average_s = 0.1;
  double zeroing_s = 1.0;
  double bos_threshold_deg = 5.0;
  double cos_tolerance_deg = 0.05;
  // Criteria (S5.2).
  double ratio_1000_max = 0.35;
  double ratio_1750_max = 0.20;
  double displacement_time_s = 1.07;
  double displacement_min_m = 1.83;
  double displacement_from_multiple = 5.0;
  double min_peak_degps = 1.0;  // a smaller first peak after the reversal is no peak
  double spin_beta_deg = 15.0;  // peak |beta| at or above this: the car spun, the run fails
};

// One run's measured channels (what the standard's data acquisition records).
struct Fmvss126Signals {
  std::vector<double> t_s;
  std::vector<double> steer_sw_deg;
  std::vector<double> yaw_rate_degps;
  std::vector<double> ay_mps2;
  std::vector<double> y_m;  // ground Y of the CG (for the comparison column only; may be empty)
  std::vector<double> beta_rad;  // sideslip, for the spin check (a run without it fails)
};
Fmvss126Signals SignalsFromTrace(const std::vector<TraceRow>& trace);

// The S7.11 events on filtered, zeroed steering.
struct Fmvss126Events {
  bool ok = false;
  std::string error;
  double zeroing_end_s = NAN;
  bool rate_hold_met = true;  // false: the first exceedance ends the zeroing range, the
                              // standard's 200 ms hold came too late or never (DetectEvents)
  double bos_s = NAN;
  double reversal_s = NAN;
  double cos_s = NAN;
  int direction = 0;  // sign of the first steer: +1 right (clockwise), -1 left (counter-clockwise)
};
// The smallest sine amplitude whose steering rate holds the rate threshold for the hold time from
// the start: threshold / (w cos(w * hold)), w = 2 pi frequency (26.8 deg for the standard's
// values).
double MinAmplitudeHoldingRateDeg(const Fmvss126Config& config);

// Finds the zeroing range end from `steer_filtered` (raw offsets allowed), then BOS, reversal and
// COS on the steering zeroed over that range.
Fmvss126Events DetectEvents(const std::vector<double>& t_s,
                            const std::vector<double>& steer_filtered_deg,
                            const Fmvss126Config& config);

// Peak of the yaw rate in the reversed direction: the first local peak after `reversal_s` of
// s(t) = -direction * yaw_rate (positive values only).
struct YawRatePeak {
  bool found = false;
  bool local = false;  // false: no local peak; the largest value after the reversal was used
  double t_s = NAN;
  double value = NAN;  // of s(t), > 0
};
YawRatePeak FirstYawRatePeakAfterReversal(const std::vector<double>& t_s,
                                          const std::vector<double>& yaw_rate, double reversal_s,
                                          int direction);

struct Fmvss126Figures {
  Fmvss126Events events;
  YawRatePeak peak;
  double yaw_rate_1000_degps = NAN;  // -direction * yaw rate at COS + 1.000 s
  double yaw_rate_1750_degps = NAN;
  double ratio_1000 = NAN;  // fraction of the peak
  double ratio_1750 = NAN;
  double lateral_displacement_m = NAN;         // double integral of ay from BOS, at BOS + 1.07 s
  double ground_lateral_displacement_m = NAN;  // ground Y change over the same time
  bool displacement_applies = false;           // amplitude >= 5A
  bool pass_1000 = false;
  bool pass_1750 = false;
  bool pass_displacement = false;  // true when it does not apply
  double peak_abs_beta_rad = NAN;  // over the record (NaN: no sideslip record)
  bool pass_peak = false;          // the first peak after the reversal >= min_peak_degps
  bool pass_spin = false;          // peak |beta| < spin_beta_deg
  bool pass = false;               // events found and every pass_* above
  std::string note;
};
// Processes one SWD run's signals (S7.11) and applies the S5.2 criteria.
Fmvss126Figures EvaluateSineWithDwell(const Fmvss126Signals& signals, double amplitude_multiple,
                                      const Fmvss126Config& config);

// A from one SIS run.
struct SisFigures {
  bool ok = false;
  std::string error;
  int direction = 0;
  double a_deg = NAN;  // magnitude, rounded to 0.1 deg
  LinearFit fit;       // ay (m/s^2) against steering (deg) over the window
  double window_from_s = NAN, window_to_s = NAN;
  double min_speed_kmh = NAN, max_speed_kmh = NAN;  // over the window
};
SisFigures EvaluateSlowlyIncreasingSteer(const Fmvss126Signals& signals, const Fmvss126Config& c,
                                         double gravity_mps2, const std::vector<double>& vx_mps);

// The SWD amplitudes for a given A (deg), with their multiples of A.
struct SwdAmplitude {
  double multiple;
  double amplitude_deg;
};
std::vector<SwdAmplitude> SwdAmplitudes(double a_deg, const Fmvss126Config& config);

// A slowly increasing steer at constant speed, built from `base` (vehicle, plant, road): from
// start_s at signed_rate_deg_per_s up to max_steer_deg, then 0.5 s more; no drive torque, scored
// from start_s. FMVSS 126's SIS and ISO 4138's ramp are both this run.
Scenario IncreasingSteerScenario(const Scenario& base, double speed_kmh, double start_s,
                                 double signed_rate_deg_per_s, double max_steer_deg,
                                 double log_dt_s);

// The runs' scenarios, built from `base` (vehicle, plant, road): the SIS with the ramp in
// `direction`, and the SWD of signed amplitude (negative: counter-clockwise first).
Scenario SlowlyIncreasingSteerScenario(const Scenario& base, int direction,
                                       const Fmvss126Config& config);
Scenario SineWithDwellScenario(const Scenario& base, double signed_amplitude_deg,
                               const Fmvss126Config& config);

struct SisRun {
  SisFigures figures;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
};
struct SwdRun {
  int direction = 0;
  double multiple = 0.0;
  double amplitude_deg = 0.0;
  RunStatus status = RunStatus::kCompleted;
  std::string message;
  Fmvss126Figures figures;
  Metrics metrics;
  std::vector<TraceRow> trace;  // kept only when asked for
};
// Simulates the SIS in `direction` with `spec` (speed held by a ProfileDriver).
SisRun RunSlowlyIncreasingSteer(const Scenario& base, const ControllerSpec& spec, int direction,
                                const Fmvss126Config& config);
// Simulates one SWD run (coasting, the profile evaluated exactly by the simulator). The spin
// check uses the larger of the trace's and the metrics' (plant-rate) peak |beta|.
SwdRun RunSineWithDwell(const Scenario& base, const ControllerSpec& spec, double multiple,
                        double amplitude_deg, int direction, const Fmvss126Config& config,
                        bool keep_trace);

// Why a run failed, every failed condition in the order status, events, spin, peak, ratios,
// displacement, joined by "; " (e.g. "|r(COS+1.000)| = 65.0 % > 35 %"); "" when it passed.
std::string SwdFailureReason(const SwdRun& run, const Fmvss126Config& config);

// The first run of the series that keeps a controller from compliance.
struct Fmvss126Failure {
  bool any = false;       // false: compliant
  int direction = 0;      // -1 left, +1 right; 0 when A was not determined
  double multiple = NAN;  // of A
  double amplitude_deg = NAN;
  std::string reason;  // SwdFailureReason, "run missing", or why A is unknown
};

// A controller's whole FMVSS 126 result.
//
// Compliance verdict: COMPLIANT iff A was determined and every run of the series SwdAmplitudes(A,
// config) (1.5A in 0.5A steps up to the larger of 6.5A and 270 deg, 300 deg cap) exists in both
// directions and passes. first_failure() names the first run, in the series' order (amplitude
// ascending, left before right), that does not; a run that is missing counts as failed.
struct Fmvss126Result {
  std::string controller;
  SisRun sis[2];  // [0] left (counter-clockwise), [1] right
  double a_deg = NAN;
  std::string error;         // A could not be determined
  std::vector<SwdRun> runs;  // amplitude-major, left then right at each amplitude
  Fmvss126Config config;     // what the series was run with (the series and the criteria)
  int passed() const;
  int failed() const;
  Fmvss126Failure first_failure() const;
  bool compliant() const;
};
// A from the two SIS runs (the mean magnitude rounded to 0.1 deg); NaN and *error if either
// failed.
double CombineA(const SisRun& left, const SisRun& right, std::string* error);

// Tables: every run with its figures and verdict.
std::string Fmvss126RunsCsv(const std::vector<Fmvss126Result>& results);
std::string Fmvss126RunsMarkdown(const Fmvss126Result& result, const Fmvss126Config& config);
// "COMPLIANT", or "NOT COMPLIANT (first failure: 7.00A left, 142.8 deg: <reason>)".
std::string Fmvss126VerdictText(const Fmvss126Result& result);
std::string Fmvss126SisMarkdown(const std::vector<Fmvss126Result>& results);

}  // namespace yawlab
