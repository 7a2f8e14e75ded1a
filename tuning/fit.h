// Fitting the 8-DOF model to measured traces with Ceres (docs/fit.md), and model
// validation against data (docs/validation.md, "Model validation against data"): `yawlab fit`.
//
// Method
// - Unknowns: the free parameters theta (any numeric VehicleParams field by its key name, e.g.
//   each axle's front_/rear_cornering_stiffness_N_per_rad, steering_delay_s,
//   steering_lag_time_constant_s; an old single tire key, cornering_stiffness_N_per_rad, frees
//   both axles as one parameter; and the road's uniform `friction_coefficient`), each optimised as
//   a multiple of its start value (so every coordinate is O(1) for the solver and for the
//   covariance's rank test; a field that starts at 0 uses 1 % of its range as the unit) inside
//   Ceres parameter bounds: the field's FieldInfo range, [0.05, 1.5] for friction. Plus, per trace
//   and segment, the segment's initial state z (below).
// - Model: the ONE templated right-hand side Derivative<T> (model/dynamics.h) stepped by the ONE
//   templated Rk4StepFromK1/Rk4Step (model/integrator.h), on double for simulations and on
//   ceres::Jet for derivatives (DynamicAutoDiffCostFunction, one pass with a Jet of 16, 20, 24 or
//   32 derivatives): no finite differences, no second model. The step is the trace's row spacing
//   split into equal sub-steps of at most max_step_s (1 ms by default: the wheel spin is stiff),
//   e.g. 10 sub-steps for a 10 ms log. After each step a wheel spin below zero is set to zero, as
//   control/simulator.cc does. In prescribed-speed mode a coarser step (FitOptions::max_step_s)
//   slows the wheel spin (its inertia x max(1, h * C_lambda * R_w^2 / (I_w * v_min))) so that its
//   eigenvalue stays within 1/h: the slip each wheel settles at is the same, it settles in a few
//   steps instead of a fraction of one (the log cannot see either).
// - Steering actuator (the model's, VehicleParams::steering_delay_s and _lag_time_constant_s):
//   the logged steering is the command; its delay reads it at t - delay (DelayedSteer,
//   tuning/fit_inputs.h: linear between rows, so a free delay has a derivative), its lag is the
//   model's state kSteerLag (an unknown of each segment start, like the others). A free lag that
//   starts at 0 starts at 0.02 s (at 0 the lag is off and has no derivative) and is bounded below
//   by two sub-steps.
// - Exogenous inputs, from the trace (never fitted):
//   steering: `delta_rw_rad` if the trace has it, else `steer_sw_deg` / steering_ratio (deg ->
//     rad); linearly interpolated between rows at the RK4 stage times.
//   speed, two modes (SpeedMode): with all four `brake_*_Nm` columns the brake torques are inputs
//     (linearly interpolated between rows; drive torque 0: a coasting or braking car) and vx is a
//     state, compared with `vx_mps` where present ("torque mode"). Without them the measured
//     `vx_mps` is prescribed: the right-hand side's vx_dot is replaced by the slope of the measured
//     speed over the row interval, so vx follows the measured speed, linearly interpolated between
//     rows, exactly, and is not an unknown ("prescribed-speed mode", for logs without wheel
//     torques). The longitudinal force that speed implies drives the wheels
//     (PrescribedSpeedTorques, tuning/fit_inputs.h): through the driven axle
//     (VehicleParams::driven_axle) when the tires must push, through the brakes of all four
//     wheels (by static load) when they must hold back; so a throttle or braking log has its wheel
//     slip and the lateral force it costs.
//   friction: the `mu` column if present (held over each row interval), else the fixed
//     FitOptions::friction_coefficient; if `friction_coefficient` is free, one uniform mu on all
//     wheels of every trace, started at the mean of the mu columns or at the option.
//   The ground pose (X, Y, psi) is not integrated (its derivatives are set to zero): on a uniform
//   road it does not feed back into the dynamics.
// - Residuals: simulated minus measured, divided by the channel's noise sigma, at every row where
//   the measurement has a value (an empty cell is skipped): yaw rate `yaw_rate_radps` (the state
//   r), lateral acceleration `ay_mps2` (the instantaneous body acceleration vy_dot + vx*r at the
//   CG: VehicleOutputs::ay_mps2 at the row's state and inputs), and where the trace has them
//   sideslip `beta_rad` (atan2(vy, vx)), roll `roll_rad`, wheel speeds `omega_*_radps`; in torque
//   mode also `vx_mps` and `ax_mps2` (vx_dot - vy*r).
// - Noise sigma per trace and channel: given (FitOptions::noise), or estimated from the data as
//   1.4826 * median(|third differences|) / sqrt(20) (EstimateNoiseSigma): differencing three times
//   is a high-pass that removes the smooth vehicle response of a 10 ms log (a 2 Hz, 0.4 rad/s yaw
//   signal leaves ~2e-4 rad/s), white noise of sigma has third differences of standard deviation
//   sqrt(20)*sigma, and the median makes the estimate robust to outliers. Floored at 1e-4 of the
//   channel's range (noise-free synthetic data).
// - Multiple shooting: each trace is split into N segments of equal row counts (FitOptions::
//   segments; 0 = one per started 8 s, at least 10 rows each; N = 1 is single shooting). Each
//   segment's initial state z is a parameter block: the 14 states that evolve (vy, r, phi, p, the
//   four wheel spins, the four lagged lateral tire forces, the two filtered accelerations; plus vx
//   in torque mode), each in units of a typical magnitude (0.1 m/s, 0.1 rad/s, 0.01 rad, 0.1
//   rad/s, 10 rad/s, 1000 N, 1 m/s^2; vx 10 m/s). A segment's cost function integrates from z and
//   returns its measurement residuals and, except for the last segment, the continuity residuals
//   (x_end - z_next) / (tolerance * magnitude). The segments run in parallel on Ceres' threads.
//   The first segment of each trace starts from a guess from its first row (measured vx, r, beta,
//   roll, wheel speeds where present, else free rolling; lagged tire forces and filtered
//   accelerations relaxed to the model's steady values) and has a weak prior (z - z_guess) with a
//   sigma of one typical magnitude: it leaves every direction the data see to the data and pins
//   those they do not (e.g. the split of the initial force between the two front tires), so that
//   the covariance is about the parameters. Later segments start from a first double simulation
//   of the whole trace with the start parameters, so every continuity gap starts at zero.
// - Continuation on the continuity penalty: a first solve with tolerance 1e-3 (Levenberg-Marquardt
//   takes long steps), then the final solve and the covariance with 1e-4, at which the result is
//   the single-shooting one (measured: estimates within 0.03 sigma, sigmas within 1 %); with 1e-3
//   alone the gaps absorb information (sigmas 30 % larger), a tight penalty from the start needs
//   two to three times the iterations.
// - Continuity residuals of segment k need z_{k+1}, which enters them linearly: the cost function
//   (SegmentCost) wraps a DynamicAutoDiffCostFunction over (theta, z_k) and adds the -z_{k+1}
//   term with its exact constant Jacobian, so the Jets carry n_theta + 14 derivatives, not + 28.
// - Huber option: a Ceres LossFunction acts on a whole residual block (here a whole segment), so
//   Huber's function is applied per residual inside the functor instead: e = r for |r| <= a,
//   sign(r) * sqrt(2a|r| - a^2) beyond, so that sum(e^2) is the Huber cost with threshold a (in
//   sigma units, default 1.345: 95 % efficiency under Gaussian noise).
// - Solver: Levenberg-Marquardt, DENSE_QR, Ceres' default tolerances, at most 50 iterations per
//   solve, residual blocks on all cores; the projected line search that Ceres runs under bounds
//   uses quadratic interpolation (the default cubic one costs a Jacobian per trial point).
// - Uncertainty: ceres::Covariance (DENSE_SVD) at the solution, the parameters' block reported as
//   standard deviations and a correlation matrix. The residuals are in units of the noise sigma;
//   where any sigma was estimated the covariance is also multiplied by the post-fit residual level:
//   the reduced chi-square (sum of squared measurement residuals / (measurements - n_theta -
//   traces * 14)), or with the Huber loss the square of 1.4826 * MAD of the residuals (the
//   inliers' level), which guards against a mis-estimated sigma. If the Jacobian is rank-deficient
//   (Covariance::Compute fails: sigma_min / sigma_max < 1e-7), the eigenvectors of J^T J below
//   that threshold name the parameters in the null space (e.g. friction in a log that never takes
//   the tires to the limit: Dugoff's force is then independent of mu, an exactly zero column);
//   they get no standard deviation and a warning, the others come from the pseudo-inverse.
//   Warnings also flag a parameter at a bound (its covariance ignores the bound) or with a
//   relative standard deviation above 10 % (poorly determined).
// - Fit quality before (start parameters, guessed initial state) and after (fitted parameters,
//   fitted first initial state), from a free simulation of each whole trace (single shooting: the
//   honest validation): per channel RMS of simulated - measured, NRMSE = RMS / (max - min of the
//   measured channel), R^2 = 1 - SSE / SST. With no free parameters nothing is solved and this is
//   the model validation.
//
// Assumptions: the trace's values are in the units of its column names (docs/file-formats.md, "CSV
// tables"); the road is uniform (one mu for all wheels at a time); torque mode: no drive torque
// (coasting or braking); prescribed-speed mode: the drive or brake torque is what the speed
// implies; the measurement noise is white and independent between channels and rows; the first
// row's guess is within about one typical magnitude of the true state (a straight run is ideal);
// the inputs are linear in time between rows.
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/controller.h"
#include "model/io/csv.h"
#include "model/io/errors.h"
#include "model/maneuver.h"
#include "model/scenario.h"
#include "model/state.h"
#include "model/vehicle_params.h"

namespace ceres {
class CostFunction;
}

namespace yawlab {

// The measured channels a fit compares with the model.
enum class FitChannel : int {
  kYawRate = 0,
  kAy,
  kBeta,
  kRoll,
  kOmegaFl,
  kOmegaFr,
  kOmegaRl,
  kOmegaRr,
  kVx,  // torque mode only (prescribed-speed mode uses it as the input)
  kAx,  // torque mode only
};
inline constexpr int kNumFitChannels = 10;
// The trace column of a channel ("yaw_rate_radps") and its unit ("rad/s").
const char* FitChannelColumn(FitChannel channel);
const char* FitChannelUnit(FitChannel channel);

// The name of the road's friction coefficient among the free parameters.
inline constexpr const char* kFrictionName = "friction_coefficient";
inline constexpr double kFrictionMin = 0.05;
inline constexpr double kFrictionMax = 1.5;

// Every name --free accepts: the VehicleParams fields in Visit order, then the old single tire
// keys (kFieldShorthands: each frees both axles' fields as ONE parameter, tied; the start vehicle
// must have them equal), then friction_coefficient.
std::vector<std::string> FreeableNames();
// Throws InputError for a name that cannot be freed (with the nearest valid name) or a duplicate.
void CheckFreeNames(const std::vector<std::string>& names);

// A measured trace, as the fit reads it. Columns that the trace lacks are empty vectors; a
// measured channel may have NaN samples (empty cells: no measurement at that row).
struct FitTrace {
  std::string file;
  std::vector<double> t_s;
  std::vector<double> steer;         // road-wheel angle (rad) or steering-wheel angle (deg)
  bool steer_is_road_wheel = false;  // `delta_rw_rad` (true) or `steer_sw_deg` (false)
  std::vector<double> vx_mps;
  std::vector<double> vy_mps;                            // optional (data checks only)
  std::array<std::vector<double>, kNumWheels> brake_Nm;  // all four or none
  std::vector<double> mu;
  std::array<std::vector<double>, kNumFitChannels> measured;

  bool HasBrakes() const { return !brake_Nm[0].empty(); }
  bool Has(FitChannel c) const { return !measured[static_cast<int>(c)].empty(); }
  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back() - t_s.front(); }
};

// The fit's view of a CSV table (its columns already carry our names). Throws InputError naming
// the file for: fewer than 3 rows, no steering column, no speed input (neither `vx_mps` nor the
// four brake columns), no measured channel, some but not all four brake columns, an empty cell in
// an input column (steering, speed, brakes, mu; with its line), a row spacing that is not
// positive.
FitTrace FitTraceFromTable(const CsvTable& table);

// Reads a CSV trace (model/io/csv.h rules) and renames its columns by `column_map` (the log's
// name -> ours, e.g. {"YawRate": "yaw_rate_radps"}; a mapping to `t_s` names the time column)
// before FitTraceFromTable. A log name may carry the log's unit in brackets and a leading '-' for
// the other sign: {"Speed[km/h]": "vx_mps"}, {"-YawRate[deg/s]": "yaw_rate_radps"}; the column is
// then converted to ours (MapUnitFactor). A map entry whose source column the file lacks, whose
// target is not a column the fit reads, or whose unit does not fit the target, is an InputError
// (with the nearest name, or the units the target takes).
FitTrace LoadFitTrace(const std::string& path,
                      const std::map<std::string, std::string>& column_map = {});

// The factor that turns a value in `unit` into the unit of our column `target` (its name's unit
// suffix): e.g. ("vx_mps", "km/h") -> 1/3.6, ("yaw_rate_radps", "deg/s") -> pi/180,
// ("ay_mps2", "g") -> 9.80665. Throws InputError listing the units `target` takes.
double MapUnitFactor(const std::string& target, const std::string& unit);

// Every column name the fit reads (t_s, inputs and channels), for --map checks and messages.
std::vector<std::string> FitColumnNames();

// Noise standard deviation of a sampled signal: 1.4826 * median(|third differences|) / sqrt(20)
// over the finite samples (NaN samples split the runs). 0 if there are fewer than 8 samples.
double EstimateNoiseSigma(const std::vector<double>& samples);

enum class SpeedMode {
  kAuto,        // torques when the trace has the four brake columns, else prescribed speed
  kPrescribed,  // vx forced to the measured speed (needs vx_mps)
  kTorques,     // brake torques as inputs (needs the brake columns)
};
enum class FitLoss { kNone, kHuber };

struct FitOptions {
  std::vector<std::string> free;  // parameter names (FreeableNames)
  int segments = 0;               // per trace; 0 = one per started 8 s (>= 10 rows each)
  FitLoss loss = FitLoss::kNone;
  double huber_threshold_sigma = 1.345;  // Huber's a, in units of the channel sigma
  std::map<std::string, double> noise;   // channel column -> given sigma (else estimated)
  double max_step_s = 0.001;             // RK4 sub-step bound
  double friction_coefficient = 1.0;     // mu where a trace has no mu column; start if free
  SpeedMode speed_mode = SpeedMode::kAuto;
  int max_iterations = 50;
  // The quality gate (tuning/fit_quality.h).
  double min_r2 = 0.8;                      // every fitted channel's R^2 at least this
  double max_direction_relative_std = 0.5;  // no parameter direction less determined than this
  int num_threads = 0;                      // 0 = all cores
  bool verbose = false;                     // Ceres' per-iteration log on stdout
  bool progress = true;  // iteration, cost and elapsed time on stderr once a solve passes 1 s
  // Asked after every solver iteration (its number, counted over both continuation stages); true
  // ends the solve there with the best iterate so far (Levenberg-Marquardt only accepts steps that
  // lower the cost). The command wires it to Ctrl-C. Empty: never stop early.
  std::function<bool(int iterations)> stop_requested;
};

struct FitQuality {
  double rms = 0;    // in the channel's unit
  double nrmse = 0;  // rms / (max - min) of the measured channel
  double r2 = 0;     // 1 - SSE/SST
};

// One channel of one trace.
struct FitChannelReport {
  int trace = 0;
  FitChannel channel = FitChannel::kYawRate;
  double sigma = 0;          // the noise level the residuals are divided by
  bool sigma_given = false;  // from FitOptions::noise (else estimated)
  int samples = 0;
  FitQuality before, after;
};

struct FitParameterReport {
  std::string name;
  std::string unit;
  double start = 0;
  double estimate = 0;
  double std_dev = 0;  // NaN when the data do not determine it (rank-deficient)
  double lower = 0, upper = 0;
  bool at_bound = false;
};

// Measured and simulated values of one trace (every channel it has), for plots.
struct FitCurves {
  std::string file;
  std::vector<double> t_s;
  std::array<std::vector<double>, kNumFitChannels> measured, before, after;
};

struct FitResult {
  VehicleParamsd start_vehicle;
  VehicleParamsd vehicle;             // the start vehicle with the fitted fields
  double friction_coefficient = 1.0;  // fitted (if free) or the fixed value used
  bool friction_free = false;
  std::vector<FitParameterReport> parameters;    // FitOptions::free order
  std::vector<std::vector<double>> correlation;  // parameters x parameters (NaN: undetermined)
  bool ok = true;            // false: the solver failed or a fitted simulation diverged
  bool solved = false;       // false: no free parameters (model validation only)
  bool converged = false;    // Ceres reported CONVERGENCE
  bool interrupted = false;  // FitOptions::stop_requested ended the solve: best so far, unconverged
  bool rank_deficient = false;
  double covariance_scale = 1.0;  // reduced chi-square applied to the covariance (or 1)
  double reduced_chi_square = 0.0;
  std::vector<std::string> warnings;
  // The quality gate (tuning/fit_quality.h): false = do not use the fitted vehicle.
  bool gate_passed = true;
  std::vector<std::string> gate_failures;    // one line per reason
  std::vector<std::string> determined;       // parameters the data determine
  std::vector<std::string> undetermined;     // "name (why not)"
  std::vector<std::string> weak_directions;  // parameter combinations the data cannot tell
  std::vector<FitChannelReport> channels;
  std::vector<FitCurves> curves;  // one per trace
  std::vector<std::string> trace_files;
  std::vector<std::string> trace_modes;  // "prescribed speed" or "torques", per trace
  std::vector<int> trace_segments;
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;
  std::string termination;     // Ceres' termination type of the final solve ("CONVERGENCE")
  std::string solver_message;  // and its message
  int num_residuals = 0;
  int num_unknowns = 0;
  double solve_time_s = 0;  // the Ceres solve
  double total_time_s = 0;  // the whole FitVehicle call
};

// Fits `options.free` of `start` to `traces`. Throws InputError for a bad free name, a speed mode
// the trace cannot serve, or a `noise` key that is not a channel (with suggestions).
FitResult FitVehicle(const std::vector<FitTrace>& traces, const VehicleParamsd& start,
                     const FitOptions& options);

// The least-squares problem behind FitVehicle, for tests: its cost functions and the parameter
// values they are evaluated at (GradientChecker), built exactly as FitVehicle builds them.
class FitProblem {
 public:
  FitProblem(const std::vector<FitTrace>& traces, const VehicleParamsd& start,
             const FitOptions& options);
  ~FitProblem();
  FitProblem(const FitProblem&) = delete;
  FitProblem& operator=(const FitProblem&) = delete;

  struct CostBlock {
    const ceres::CostFunction* cost;
    std::vector<double*> parameters;  // current values, one pointer per parameter block
    std::string label;                // "trace 0 segment 2", "trace 0 prior"
  };
  std::vector<CostBlock> CostBlocks() const;
  FitResult Solve();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Reports. The JSON (fit.json) and Markdown (report.md) name every number's unit; `plots` are
// the PNG file names (relative to the report) to embed.
nlohmann::json FitResultJson(const FitResult& result);
std::string FitReportMarkdown(const FitResult& result, const std::vector<std::string>& plots);
std::string FitSummaryText(const FitResult& result);
// t_s, then measured_/before_/fitted_<column> for every channel of the trace.
std::string FitCurvesCsv(const FitCurves& curves);

// Synthetic traces made by yawlab itself (data/traces/): the simulator on `scenario` (its plant is
// the truth) with `controller` (nullptr: uncontrolled; a test's brake profile for torque-mode
// traces), rows every scenario.log_dt_s, only t_s and `columns` (trace column names,
// docs/file-formats.md, "trace.csv"), with white Gaussian noise of the given sigma added per column
// (Box-Muller on a seeded mt19937_64, drawn row by row in `columns` order, so the file is the same
// on any platform).
struct SyntheticTraceSpec {
  Scenario scenario;
  Controller* controller = nullptr;
  std::vector<std::string> columns;
  std::map<std::string, double> noise;  // column -> sigma
  unsigned seed = 1;
};
// Throws std::runtime_error if the run does not complete or a column is unknown.
CsvTable MakeSyntheticTrace(const SyntheticTraceSpec& spec);
// The table as CSV text (header, then FormatCsvNumber cells), as ReadCsv reads it back.
std::string CsvTableText(const CsvTable& table);

// A linear chirp on the steering wheel as a table with one point per `dt_s`: 0 until start_s, then
// amplitude_deg * sin(2*pi*(f0*tau + (f1 - f0)*tau^2 / (2*(end_s - start_s)))), tau = t - start_s,
// up to end_s. A table at the log's rows is exactly what the fit interpolates, so the trace's
// steering input is the simulated one.
SteeringProfile ChirpSteering(double amplitude_deg, double f0_hz, double f1_hz, double start_s,
                              double end_s, double dt_s);

}  // namespace yawlab
