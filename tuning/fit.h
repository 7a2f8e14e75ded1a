// `yawlab fit`: fits named vehicle fields (VehicleParams keys) and the road's friction to
// measured traces with Ceres, running the one templated 8-DOF model (model/dynamics.h) on
// ceres::Jet; with no free parameters it is the model validation. The method,
// its numerical choices and its measured accuracy are in docs/fit.md.
//
// Contract:
// - Inputs: FitTrace columns in the units of their names (LoadFitTrace converts
//   a --map unit). The steering column is the actuator's command; in prescribed-speed mode the
//   measured vx is an input and the drive or brake torque is what it implies (through
//   VehicleParams::driven_axle, or all four brakes); in torque mode the brake torques are inputs
//   and there is no drive torque.
// - Residuals: simulated minus measured over the noise sigma (given or estimated), at every row
//   with a measurement, over single or multiple shooting; the first initial state is fitted
//   under a weak prior around a guess from the first row.
// - Output: estimates with standard deviations from ceres::Covariance (scaled by the reduced
//   chi-square where a sigma was estimated), per-channel quality before and after from a free
//   simulation of each whole trace, and the quality gate's verdict (tuning/fit_quality.h).
// - Bad input throws InputError naming the file, column, key or line.
// Assumptions: a uniform road (one mu for all wheels at a time), white noise independent
// between channels and rows, inputs linear in time between rows, a first row within about one
// typical magnitude of the guess.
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
#include "model/state.h"
#include "model/vehicle_params.h"
#include "sim/maneuver.h"
#include "sim/scenario.h"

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
  // Prescribed speed: a deceleration the tires must give brakes every wheel by its static load
  // (true), or every wheel rolls along and the deceleration is the measured speed's alone (false:
  // for a log whose speed's slope is not the car's deceleration, docs/fit.md).
  bool prescribed_brakes = true;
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
// FitColumnNames()), with white Gaussian noise of the given sigma added per column (Box-Muller on a
// seeded mt19937_64, drawn row by row in `columns` order, so the file is the same on any platform).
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
